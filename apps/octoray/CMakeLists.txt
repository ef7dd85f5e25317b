# The CLI: subcommands are registered in main.cpp (see commands.hpp).
