"""Monte Carlo campaigns of the plant loop (docs/campaigns.md).

A TOML spec names the model, the scenario (spart.nps by default, or a user's function of
(model, parameters, seed) returning metrics), the dispersions, the number of cases, a master
seed and the metrics' requirements. Cases run in chunks on a Dask cluster (an embedded local
one by default) and stream to a Parquet dataset, one file per chunk; any case reruns alone to
the bit from its seed.

    from spart import campaign
    spec = campaign.load("examples/campaign/nps.toml")
    result = campaign.run(spec, "out", workers=2)       # resume=True runs only the missing cases
    row = campaign.rerun(spec, case=17)                 # == the dataset's row 17
    campaign.report(spec, "out")                        # out/_report/report.md and PNGs

    python -m spart.campaign run examples/campaign/nps.toml --out out [--workers 2] [--resume]
"""

from .dispersions import Dispersion, Distribution, KINDS
from .engine import Result, case_seed, read, rerun, run, run_case
from .report import report, summarize, wilson
from .spec import NPS_METRICS, Spec, SpecError, load, loads

__all__ = ["Dispersion", "Distribution", "KINDS", "NPS_METRICS", "Result", "Spec", "SpecError", "case_seed", "load",
           "loads", "read", "report", "rerun", "run", "run_case", "summarize", "wilson"]
