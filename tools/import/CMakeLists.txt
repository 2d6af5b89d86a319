# tako-import: the program behind `./tako import` (docs/import.md).
tako_add_tool(tako-import SOURCES main.cpp LIBS tako::assets)
