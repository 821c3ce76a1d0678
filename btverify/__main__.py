import sys

from btverify.program import main

sys.exit(main())
