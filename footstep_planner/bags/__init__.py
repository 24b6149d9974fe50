# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
rosbag2 bags: read (MCAP and sqlite3), write (MCAP), record, replay through the planner.

* :mod:`.reader` -- :class:`~.reader.BagReader`: bag directories (split bags in order) or bare
  ``.mcap``/``.db3`` files as rosbag2 writes them; messages as CDR bytes in log-time order;
  damage reported with its position (:mod:`.mcap_scan` does the tolerant record walk,
  :mod:`.sqlite_scan` the tolerant row walk and page salvage of sqlite3 files).
* :mod:`.writer` -- :class:`~.writer.BagWriter`: bags ``ros2 bag info/play`` and Foxglove accept
  (metadata.yaml v9, profile ros2, full definitions from :mod:`.typesupport`).
* :mod:`.record_cli` -- ``footstep-planner record OUT [topics...]``.
* :mod:`.replay` -- the replay engine (the node's runtime on the bag's clock);
  :mod:`.replay_cli` -- ``footstep-planner replay BAG``; :mod:`.live_player` -- ``--live``.
* :mod:`.offline_demo` -- the demo's recording made without DDS (benchmark, tests).

Messages are only ever serialised/deserialised with ``rclpy.serialization``; converting their
fields into our types is ``msg_adapters``' job.
"""
