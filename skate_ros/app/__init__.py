"""The skate command: its subcommands, a run's CSV, run.mcap and plots, the paper's figures."""
