import sys

from jointnet.cli import main

sys.exit(main())
