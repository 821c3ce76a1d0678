import sys

from btverify.cli import main

sys.exit(main())
