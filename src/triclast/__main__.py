import sys

from triclast.cli import main

sys.exit(main())
