import sys

from ubibot.cli import main

sys.exit(main())
