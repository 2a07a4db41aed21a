"""Human skeleton traces: the project trace format, importers and synthesis.

Modules:
  trace_io   read/write the project trace format (docs/DESIGN.md §8), strict validation
  align      sensor-to-world alignment (thesis §4.1.1, §5.1.1)
  mapping    source-joint -> project-joint mapping tables and the --map override syntax
  bvh        BVH motion capture importer (python -m traces.bvh --help)
  kinect2    Kinect v2 CSV importer (python -m traces.kinect2 --help)
  k4abt      Azure Kinect Body Tracking JSON importer (python -m traces.k4abt --help)
  body       standing-person body model (anthropometry, arm inverse kinematics)
  synth      seeded reach / withdraw / walk-by synthesis (python -m traces.synth --help)
  check      validate traces and print a summary (python -m traces.check --help)

All positions are metres in the world frame: origin on the floor under the robot base, z up,
the person on the -y side of the table.
"""

from .trace_io import JOINTS, COLUMNS, Trace, TraceFormatError, read_trace, write_trace

__all__ = ["JOINTS", "COLUMNS", "Trace", "TraceFormatError", "read_trace", "write_trace"]
