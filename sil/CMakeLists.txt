add_subdirectory(lcmtypes)
