# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""``python -m footstep_planner`` is ``footstep-planner``."""
import sys

from footstep_planner.cli import main

sys.exit(main())
