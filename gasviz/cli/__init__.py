"""The `gasviz` command: its commands (`commands`, the Typer app), the options
made from the scenes' declarations (`options`), the report of a run
(`report`), signals and exits (`stopping`) and the entry point (`main`)."""
