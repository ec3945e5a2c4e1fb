"""The experiment grid: inputs (a style atlas, a target G-buffer, maybe a ground truth) and the
strategies run on them, and run_case(), the one task a Dask worker runs.

Everything here is a deterministic function of plain, picklable specs (tuples and dicts), so a
worker on another machine rebuilds the same inputs from the spec and the same seed gives the same
pixels. Inputs are cached per worker process (the same input serves many strategies).
"""
import functools
import math
import os
import time

import numpy as np

import stylespheres as ss

# The checkout whose data/ (meshes, bundled styles) the inputs come from. Workers of an existing
# cluster get grid.py uploaded to a scratch folder, so run.py tells them where it is (set_repo).
REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def set_repo(path):
    global REPO
    if not os.path.isdir(os.path.join(path, "data", "meshes")):
        raise ValueError(f"--worker-repo {path!r}: no data/meshes there (a stylespheres checkout is needed)")
    REPO = path
    build_input.cache_clear()
    return path

STYLES = ("grain", "hatching", "stipple", "watercolor", "outlined")
ATLAS_SEED = 1  # the atlas and the truth are drawn by the same hand; the floor by seed 2
FLOOR_SEED = 2

# name -> (preset, SynthOptions keywords over it, AnalogyOptions keywords or None, group).
# "targeted" is the paper preset; the ablations change one field of it each; "coherent" is the
# default mode, beyond the paper, with its own preset.
STRATEGIES = {
    "targeted": ("paper", {}, None, "main"),
    "envmap": ("paper", {"search": "envmap"}, None, "main"),
    "full-flann": ("paper", {"search": "full-flann"}, {}, "main"),
    "full-exact": ("paper", {"search": "full-exact"}, {}, "main"),
    "coherent": ("coherent", {"search": "coherent"}, None, "main"),
    "noise-init": ("paper", {"init": "noise"}, None, "ablation"),
    "uniform-weights": ("paper", {"weighting": "uniform"}, None, "ablation"),
    "rgb-feature": ("paper", {"feature": "rgb"}, None, "ablation"),
    "order-random": ("paper", {"order": "random"}, None, "ablation"),
    "order-interval": ("paper", {"order": "interval"}, None, "ablation"),
    "window-3": ("paper", {"window": 3}, None, "ablation"),
    "window-9": ("paper", {"window": 9}, None, "ablation"),
    "patch-3": ("paper", {"patch": 3}, None, "ablation"),
    "patch-7": ("paper", {"patch": 7}, None, "ablation"),
    "silhouette-off": ("paper", {"silhouette": False}, None, "ablation"),
}
# Not a synthesis: the same style drawn by another hand on the target (the floor of every distance).
FLOOR = "floor"


def preset_options(preset):
    """ss.SynthOptions of a named preset ("paper", "coherent"). Builds without presets in Python had
    the paper's settings as SynthOptions() defaults and coherent as search="coherent" on them."""
    for f in (getattr(ss.SynthOptions, "preset", None), getattr(ss, "synth_preset", None)):
        if callable(f):
            return f(preset)
    return ss.SynthOptions()


def strategy_options(strategy, **extra):
    """(SynthOptions, AnalogyOptions or None) for a strategy name, with `extra` fields set."""
    preset, kw, akw, _ = STRATEGIES[strategy]
    opts = preset_options(preset)
    for k, v in {**kw, **extra}.items():
        setattr(opts, k, v)
    opts.check()
    return opts, (ss.AnalogyOptions(**akw) if akw is not None else None)


def available_strategies():
    """The strategies this build of stylespheres accepts (coherent only once the synth module has it)."""
    out = []
    for name in STRATEGIES:
        try:
            strategy_options(name)
        except (ValueError, AttributeError):
            continue
        out.append(name)
    return out


# ---------------------------------------------------------------- inputs
# An input spec is a tuple: ("procedural", style, target, size, atlas_size) with a ground truth,
# ("bundled", atlas_json_name, mesh_name, size, 0) without one, or ("real", image_path, mesh_name,
# size, atlas_size): a real drawn sphere (calibrated by ss.calibrate) or a matcap (a file in a folder
# named matcaps*: the sphere fills the square), without a truth.
REAL_ATLAS = 128  # real style spheres are brought to the procedural atlases' size


def input_name(spec):
    kind, style, target, size, _ = spec
    if kind == "procedural":
        return f"{style}/{target}{size}"
    if kind == "real":
        return f"real-{os.path.splitext(os.path.basename(style))[0]}/{os.path.splitext(target)[0]}{size}"
    return f"{os.path.splitext(style)[0]}/{os.path.splitext(target)[0]}{size}"


def is_matcap(path):
    return os.path.basename(os.path.dirname(os.path.abspath(path))).lower().startswith("matcap")


def _block_mean(rgb, f):
    """Area downsampling by an integer factor (numpy only: no OpenCV in Python here)."""
    h, w = (rgb.shape[0] // f) * f, (rgb.shape[1] // f) * f
    a = rgb[:h, :w].astype(np.float32).reshape(h // f, f, w // f, f, 3).mean(axis=(1, 3))
    return np.clip(np.rint(a), 0, 255).astype(np.uint8)


def real_atlas(path, size=REAL_ATLAS):
    """The atlas of a real style sphere: a matcap's inscribed disc, or sphere_calibrate's pipeline
    on a drawing (raises ValueError when it finds no sphere)."""
    rgb = ss.load_image(path)
    if is_matcap(path):
        f = max(1, int(round(min(rgb.shape[:2]) / size)))
        rgb = _block_mean(rgb, f) if f > 1 else rgb
        h, w = rgb.shape[:2]
        return ss.Atlas.from_image(rgb, disc=((w - 1) / 2, (h - 1) / 2, min(w, h) / 2 - 0.5),
                                   margin=max(8, size // 16))
    atlas, _ = ss.calibrate(rgb, ss.CalibOptions(size=size))
    return atlas


def has_truth(spec):
    return spec[0] == "procedural"


def _target(target, size):
    band = 10
    if target == "sphere":
        return ss.procedural.sphere_gbuffer(size, size * 0.42, band)
    if target in ("torus", "blob", "ellipsoid", "capsule"):
        k = size / 800.0  # TargetOptions defaults are for 800 px; scale every length
        t = ss.procedural.TargetOptions(shape=target, width=size, height=size, band=band)
        t.radius, t.minor_radius, t.half_length = 250 * k, 100 * k, 120 * k
        t.axes = tuple(a * k for a in t.axes)
        t.spheres = [(x * k, y * k, z * k, r * k) for (x, y, z, r) in t.spheres]
        t.smoothness = 60 * k
        t.rotation = (60.0, 0.0, 20.0) if target == "torus" else (10.0, 25.0, 0.0)
        return ss.procedural.analytic_target(t)
    mesh = os.path.join(REPO, "data", "meshes", target + ("" if target.endswith(".obj") else ".obj"))
    return ss.render(mesh, ss.Camera(width=size, height=size, azimuth=30, elevation=15, fill=0.85), band)


@functools.lru_cache(maxsize=8)
def build_input(spec):
    """(atlas, gbuffer, truth or None, floor or None) for an input spec."""
    kind, style, target, size, atlas_size = spec
    if kind == "procedural":
        o = ss.procedural.StyleOptions.defaults(style, seed=ATLAS_SEED)
        atlas = ss.procedural.make_atlas(o, atlas_size, max(8, atlas_size // 16))
        gb = _target(target, size)
        truth = ss.procedural.draw(gb, o)
        o.seed = FLOOR_SEED
        floor = ss.procedural.draw(gb, o)
        return atlas, gb, truth, floor
    if kind == "real":
        return real_atlas(style, atlas_size), _target(target, size), None, None
    atlas = ss.Atlas.load(os.path.join(REPO, "data", "styles", style))
    return atlas, _target(target, size), None, None


# ---------------------------------------------------------------- metrics

def _flat(prefix, d, out):
    for k, v in d.items():
        if isinstance(v, dict):
            _flat(f"{prefix}{k}.", v, out)
        elif isinstance(v, (int, float, bool)) or v is None:
            out[prefix + k] = float("nan") if v is None else float(v)


def _atlas_texture_distance(out_rgb, mask, atlas):
    """Truth-free: texture-statistics distance between the output in the object and the atlas's
    drawn disc, by ss::metrics::texture_distance's formulas (mean |ln((Ea+1)/(Eb+1))| over scales;
    half the L1 between orientation histograms), on stats taken over the two different regions."""
    a = ss.metrics.texture_stats(out_rgb, mask)
    b = ss.metrics.texture_stats(atlas.rgb, ss.metrics.atlas_domain(atlas))
    ea, eb = np.asarray(a["band_energy"]), np.asarray(b["band_energy"])
    ha, hb = np.asarray(a["orientation"]), np.asarray(b["orientation"])
    return float(np.mean(np.abs(np.log((ea + 1) / (eb + 1))))), float(0.5 * np.abs(ha - hb).sum())


def measure(out_rgb, source, spec, atlas, gb, truth):
    row = {}
    mask = gb.mask
    if truth is not None:
        scores = ss.metrics.compare(out_rgb, truth, gb, source=source, atlas=atlas if source is not None else None)
        _flat("", scores.to_dict(), row)
    elif source is not None:
        st = ss.metrics.source_stats(source, out_rgb, mask, atlas)
        fields = ("pixels", "mean_run_length", "atlas_share", "coherent_pairs", "seam_pairs", "coherent_jump",
                  "seam_jump", "seam_contrast")
        _flat("object.source.", {k: getattr(st, k) for k in fields}, row)
    be, orient = _atlas_texture_distance(out_rgb, mask, atlas)
    row["atlas.band_energy_distance"] = be
    row["atlas.orientation_distance"] = orient
    row["atlas.patch_distance"] = float(
        ss.metrics.sliced_wasserstein(out_rgb, mask, atlas.rgb, ss.metrics.atlas_domain(atlas)))
    return row


# ---------------------------------------------------------------- one task

def run_case(spec, strategy, threads=1):
    """Runs one strategy on one input; returns (row dict, output HxWx3 uint8 or None). A real
    drawing in which no sphere is found gives a row with an "error" and no output. The envmap row
    carries the atlas image under "_atlas" (for the montage; run.py saves and drops it)."""
    row = {"input": input_name(spec), "kind": spec[0], "style": spec[1], "target": spec[2], "size": spec[3],
           "atlas_size": spec[4], "strategy": strategy}
    try:
        atlas, gb, truth, floor = build_input(spec)
    except ValueError as e:
        if spec[0] != "real":
            raise
        row.update(group=STRATEGIES.get(strategy, (0, 0, 0, "reference"))[3], seconds=float("nan"),
                   error=str(e).splitlines()[0][:200])
        return row, None
    row["pixels"] = int(np.count_nonzero(gb.mask))
    if strategy == FLOOR:
        row.update(group="reference", seconds=0.0)
        out, source = floor, None
    else:
        group = STRATEGIES[strategy][3]
        opts, analogy = strategy_options(strategy, seed=0, threads=threads)
        t0 = time.perf_counter()
        res = ss.synthesize(atlas, gb, opts, analogy)
        row.update(group=group, seconds=time.perf_counter() - t0)
        out, source = np.asarray(res.rgb), res.source
    row.update(measure(out, source, spec, atlas, gb, truth))
    if strategy == "envmap":
        row["_atlas"] = np.asarray(atlas.rgb)
    return row, out


def finite(x):
    return x is not None and isinstance(x, float) and math.isfinite(x)
