"""Loads a run's tables the way a researcher would (pandas, warnings as errors) and checks that
they are tidy: typed columns, no empty knob cells, the long table equal to the wide one.
Usage: check_tables.py OUTPUT_DIR. Exits non-zero with a message on the first problem."""
import json
import math
import sys
import warnings

warnings.simplefilter("error")  # a DtypeWarning or a FutureWarning is a failure
import pandas as pd  # noqa: E402

out = sys.argv[1]


def fail(msg):
    print(f"check_tables: {msg}")
    sys.exit(1)


wide = pd.read_csv(f"{out}/results.csv")
long = pd.read_csv(f"{out}/results_long.csv")
for col in ("row_key", "scene_id", "effect", "tier", "setting"):
    if col not in wide or wide[col].isna().any():
        fail(f"results.csv: identity column {col} missing or empty")
if not set(wide["tier"]) <= {"current-gen", "dx11"}:
    fail(f"results.csv: tiers {set(wide['tier'])}")
if long["value"].dtype.kind != "f":
    fail(f"results_long.csv: value is {long['value'].dtype}, not float")
if long["unit"].isna().any():
    fail("results_long.csv: a metric without a unit")

bools = {"ao": ["mirrored_taps", "random_rotation", "reversed_z", "all.resolved", "gt.from_cache"],
         "motion_blur": ["branch_on_velocity", "alternate_velocities", "all.resolved", "gt.from_cache"]}
knobs = {"ao": ["taps", "radius", "bias", "intensity", "spiral_turns", "mip_levels", "mip_offset", "falloff",
                "normals", "blur_radius", "blur_depth_sensitivity", "depth_format", "normal_encoding",
                "gt.target_stderr", "gt.max_samples", "gt.sampler", "gt.weighting", "gt.rays"],
         "motion_blur": ["taps", "max_radius", "tile_size", "radius_unit", "jitter", "soft_depth_extent",
                         "center_weight", "velocity_encoding", "max_radius_px", "tile_size_px",
                         "gt.target_stderr", "gt.max_samples", "gt.sampler", "gt.exposure", "gt.rays"]}
for effect in ("ao", "motion_blur"):
    t = pd.read_csv(f"{out}/results_{effect}.csv")
    for col in bools[effect]:
        if t[col].dtype != bool:
            fail(f"results_{effect}.csv: {col} is {t[col].dtype}, not bool")
    for col in knobs[effect]:
        if t[col].isna().any():
            fail(f"results_{effect}.csv: {col} has empty cells")
    for col in [c for c in t.columns if c.endswith("_source")]:
        if not set(t[col]) <= {"set", "auto", "none"}:
            fail(f"results_{effect}.csv: {col} holds {set(t[col])}")
        if (t[col] == "none").any() and not t.loc[t[col] == "none", col[:-7]].isna().all():
            fail(f"results_{effect}.csv: {col[:-7]} has a value where it is none")

# The long table is the wide one, reshaped.
wide_by_key = wide.set_index("row_key")
checked = 0
for r in long.itertuples(index=False):
    col = f"{r.mask}.{r.metric}" if f"{r.mask}.{r.metric}" in wide_by_key.columns else r.metric
    if col not in wide_by_key.columns:
        fail(f"results_long.csv: {r.metric} over {r.mask} is not a column of results.csv")
    w = wide_by_key.at[r.row_key, col]
    w = float(w) if not isinstance(w, str) else float("nan")
    same = (math.isnan(w) and math.isnan(r.value)) or w == r.value
    if not same:
        fail(f"{r.row_key} {col}: long {r.value} vs wide {w}")
    checked += 1
if checked == 0:
    fail("results_long.csv is empty")

doc = json.load(open(f"{out}/results.json"))
rows = pd.json_normalize(doc["rows"], sep="/")
if len(rows) != len(wide):
    fail(f"results.json has {len(rows)} rows, results.csv {len(wide)}")
run = json.load(open(f"{out}/run.json"))
for field in ("spec", "command_line", "versions", "device", "cpu", "started_utc", "finished_utc"):
    if field not in run:
        fail(f"run.json: no {field}")
print(f"check_tables: ok ({len(wide)} rows, {checked} long cells)")
