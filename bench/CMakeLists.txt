# Populated as the folder gets code.
