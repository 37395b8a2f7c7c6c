import sys

try:
    from jointnet.cli import main

    sys.exit(main())
except KeyboardInterrupt:  # Ctrl-C before the command started (imports)
    sys.stderr.write("jointnet: interrupted: stopped by Ctrl-C\n")
    sys.exit(130)
