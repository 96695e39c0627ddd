"""A sweep's results: reading its run folders (run_files), methods described
by data (methods), statistics (launch/stats.py), tables (tables) and the
curves figure (figures); launch/aggregate.py is the command line."""
