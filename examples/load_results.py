"""Results as pandas tables: a small campaign in the fast ModelWorld, written to SQLite, read back with
`pushlab.results.load` (a store, or a demo's experiment.json, gives the same columns).

Angles are radians and lengths metres in every column (the store's "units" entry says so).
"""

import tempfile
from pathlib import Path

from pushlab import results
from pushlab.experiments.config import CampaignConfig
from pushlab.experiments.runner import run_campaign
from pushlab.experiments.store import ResultStore

config = CampaignConfig(materials=("paper", "rubber"), methods=("sampling", "mean"), costs=("distance",),
                        trials=3, seed=0, world="model")
with tempfile.TemporaryDirectory() as tmp:
    path = Path(tmp) / "small.sqlite"
    store = ResultStore.create(path, resume=False)
    store.claim_campaign(config.__dict__)
    store.add_cells(config.cells())
    run_campaign(config, store, workers=1, progress=False)
    store.close()
    r = results.load(path)

print(r.trials.groupby(["material", "method"])[["reached", "pushes", "final_true_distance"]].mean().round(3))
print()
one = r.pushes[r.pushes.source == r.trials.source[0]].query("trial_index == 0")
print(one[["push", "true_x", "true_y", "true_theta", "modes"]].round(3).to_string(index=False))
print()
print("units:", r.meta["units"])
