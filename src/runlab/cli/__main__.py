"""``python -m runlab.cli``."""

from runlab.cli import main

raise SystemExit(main())
