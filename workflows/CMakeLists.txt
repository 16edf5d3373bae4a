# The `mush` driver: runs workflow INI files, validation cases and exchange utilities.
