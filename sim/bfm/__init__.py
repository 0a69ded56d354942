"""Bus models for the NCU testbenches: FSL source/sink/scoreboard (fsl), OPB (opb), bulk
vector runs of the arithmetic benches (bulk)."""
