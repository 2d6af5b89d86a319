# tako-sim: the headless runner behind `./tako sim`.
tako_add_tool(tako-sim SOURCES main.cpp LIBS tako::assets tako::sim)
