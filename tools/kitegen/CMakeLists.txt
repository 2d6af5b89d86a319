# tako-kitegen: re-makes the shipped kites' painted meshes (content/kites/NAME.glb).
tako_add_tool(tako-kitegen SOURCES main.cpp Painting.cpp LIBS tako::assets)
