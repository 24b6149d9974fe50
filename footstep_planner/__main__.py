"""``python -m footstep_planner`` is ``footstep-planner``."""
import sys

from footstep_planner.cli import main

sys.exit(main())
