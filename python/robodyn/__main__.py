"""`python -m robodyn`: the robodyn command line."""

from .cli import main

raise SystemExit(main())
