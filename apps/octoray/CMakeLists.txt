# The CLI: subcommands are registered in main.cpp (see commands.hpp).
# Branch mls adds, to octoray_cli's sources: mls_command.cpp mls_output.cpp
# (mls_command.cpp uses run_command from branch cli).
