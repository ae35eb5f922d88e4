import sys

from keepout.cli import main

sys.exit(main())
