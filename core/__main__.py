"""`python -m core SOURCE.png TARGET.png -o DIR`: see core.cli."""

from .cli import main

raise SystemExit(main())
