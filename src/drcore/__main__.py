import sys

from drcore.cli import main

sys.exit(main())
