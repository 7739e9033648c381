"""Limits on what dpdesign reads and computes, stated once (docs/reliability.md lists them).
Input beyond a limit is refused with exit code 2 naming the file and the limit; none of them
is reached by a real design."""

#: bytes of one YAML, JSON or CSV input file
MAX_FILE_BYTES = 16 * 2**20
#: nesting depth of a YAML or JSON document (mappings and lists within each other)
MAX_DEPTH = 64
#: values of a YAML document counted with every alias expanded (an alias bomb is refused)
MAX_NODES = 2_000_000
#: characters of a design, scenario or thruster name (names become file names)
MAX_NAME_LENGTH = 100
#: states of a plant given as matrices (``kind: lti-plant``, gain files' state spaces)
MAX_STATES = 400
#: steps of one simulation (duration / step); 30 min at 0.05 s is 36 000
MAX_SIM_STEPS = 2_000_000
#: rows of a demand CSV for ``dpdesign allocate``
MAX_CSV_ROWS = 5_000_000
#: seconds of any time in a scenario (set-point times, ramps); about 30 years, far beyond any
#: run (MAX_SIM_STEPS steps of at most 0.5 s), and small enough that its powers stay finite
MAX_TIME_S = 1e9
#: characters of a path written in a spec (PATH_MAX of Linux)
MAX_PATH_LENGTH = 4096
