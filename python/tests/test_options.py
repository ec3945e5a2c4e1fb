"""The options classes' attributes come from the C++ field registries: field_info() describes every
field (name, flag, type, default, range, group, help, choices), each field is an attribute that
reads back what it is given, and analogy_render's flags (field_info()["flag"]) set the same fields:
the same options through Python and through the command line give the same pixels."""
import math
import os
import subprocess

import numpy as np
import pytest

import stylespheres as ss
from conftest import requires

TYPES = {"bool": bool, "int": int, "count": int, "real": float, "choice": str, "text": str}


def other_value(info, cls=None):
    """A value of the field's type, inside its range, other than its default (a text: one of its
    forms that the class takes as it is)."""
    d = info["default"]
    if info["type"] == "bool":
        return not d
    if info["type"] == "choice":
        return next(c for c in info["choices"] if c != d)
    if info["type"] == "text":
        def taken(c):
            try:
                cls(**{info["name"]: c})
            except ValueError:
                return False
            return True
        return next(c for c in info["choices"] if c != d and taken(c))
    lo, hi = info["min"], info["max"]

    def inside(x):
        if info["odd"] and x % 2 == 0:
            return False
        low = lo is None or (x > lo if info["min_open"] else x >= lo)
        high = hi is None or (x < hi if info["max_open"] else x <= hi)
        return low and high

    tries = [d + 2, d - 2, d + 1, d - 1] if info["type"] in ("int", "count") else [d + 1, d - 1, d / 2, d * 2 + 0.5]
    return next(x for x in tries if x != d and inside(x))


def classes():
    out = [ss.SynthOptions, ss.OutputOptions]
    for name in ("AnalogyOptions", "Camera", "MeshLoadOptions"):
        if hasattr(ss, name):
            out.append(getattr(ss, name))
    return out


@pytest.mark.parametrize("cls", classes(), ids=lambda c: c.__name__)
def test_field_info_describes_every_attribute(cls):
    info = cls.field_info()
    assert [f["name"] for f in info] == list(cls.fields)
    o = cls()
    for f in info:
        assert set(f) == {"name", "flag", "type", "default", "min", "max", "min_open", "max_open", "odd", "group",
                          "help", "expected", "choices"}
        assert getattr(o, f["name"]) == f["default"], f["name"]
        assert isinstance(f["default"], TYPES[f["type"]]), f["name"]
        assert f["flag"].startswith("--") and "_" not in f["flag"] and f["help"] and f["group"], f["name"]
        assert (f["choices"] is not None) == (f["type"] in ("choice", "text")), f["name"]
        if f["choices"] and f["type"] == "choice":
            assert f["default"] in f["choices"]


@pytest.mark.parametrize("cls", classes(), ids=lambda c: c.__name__)
def test_each_field_is_reachable_from_python_and_only_itself_changes(cls):
    info = cls.field_info()
    base = cls()
    for f in info:
        v = other_value(f, cls)
        o = cls()
        setattr(o, f["name"], v)  # (some values pass check() only with others: coherent refuses init noise)
        assert getattr(o, f["name"]) == v, f["name"]
        for g in info:
            if g["name"] != f["name"]:
                assert getattr(o, g["name"]) == getattr(base, g["name"]), (f["name"], g["name"])
        if f["type"] in ("int", "real") and f["max"] is not None and math.isfinite(f["max"]):
            with pytest.raises(ValueError, match=f["name"]):
                above = int(f["max"]) + 2 if f["type"] == "int" else f["max"] + 1e-6 * max(1, abs(f["max"]))
                cls(**{f["name"]: above})


def test_synth_field_info_is_the_cpp_registry():
    info = {f["name"]: f for f in ss.SynthOptions.field_info()}
    w = info["window"]
    assert (w["type"], w["min"], w["max"], w["odd"], w["flag"]) == ("int", 1.0, 31.0, True, "--window")
    assert w["expected"] == "an odd number from 1 to 31"
    assert info["search"]["choices"] == ["targeted", "envmap", "full-flann", "full-exact", "coherent"]
    assert info["tone_weight"]["flag"] == "--tone-weight" and info["tone_weight"]["group"] == "coherent-mode tuning"
    assert info["seed"]["type"] == "count" and info["seed"]["min"] is None
    assert info["sigma"]["min_open"] and not info["sigma"]["max_open"]
    if hasattr(ss, "MeshLoadOptions"):
        assert {f["name"]: f["flag"] for f in ss.MeshLoadOptions.field_info()}["normals"] == "--vertex-normals"


def test_output_options_are_analogy_renders_flags():
    info = {f["name"]: f for f in ss.OutputOptions.field_info()}
    assert (info["background"]["flag"], info["background"]["type"], info["background"]["default"]) == ("--background", "text", "paper")
    assert info["background"]["choices"] == ["paper", "paper-flat", "transparent", "color:#rrggbb"]
    assert (info["bit_depth"]["flag"], info["bit_depth"]["default"], info["bit_depth"]["expected"]) == ("--bit-depth", 8, "8 or 16")
    assert ss.OutputOptions(background="color:#203040", bit_depth=16).background == "color:#203040"
    with pytest.raises(ValueError, match="background = 'purple'"):
        ss.OutputOptions(background="purple")
    with pytest.raises(ValueError, match="bit_depth = 12: expected 8 or 16"):
        ss.OutputOptions(bit_depth=12)
    with pytest.raises(TypeError, match="OutputOptions.background: expected str"):
        ss.OutputOptions(background=3)


def test_python_types_are_refused_naming_the_field():
    with pytest.raises(TypeError, match="SynthOptions.window: expected int"):
        ss.SynthOptions(window=3.5)
    with pytest.raises(TypeError, match="SynthOptions.search: expected str"):
        ss.SynthOptions(search=1)
    with pytest.raises(ValueError, match="seed = -1"):
        ss.SynthOptions(seed=-1)
    with pytest.raises(ValueError, match="window"):
        ss.SynthOptions(window=2**40)
    assert ss.SynthOptions(seed=2**64 - 1).seed == 2**64 - 1
    assert ss.SynthOptions(sigma=2).sigma == 2.0  # an int for a real
    assert ss.SynthOptions(silhouette=0).silhouette is False


def _cli(value):
    if isinstance(value, bool):
        return "on" if value else "off"
    return repr(value) if isinstance(value, float) else str(value)


@requires("synth", "synthesize")
def test_every_synth_field_set_by_flag_or_attribute_gives_the_same_pixels(tmp_path, atlas, gbuffer):
    """Every field the coherent sweep takes set to another value, through the flags named by
    field_info() and through the attributes: analogy_render and ss.synthesize agree to the pixel."""
    app = os.environ.get("SS_ANALOGY_RENDER")
    if not app:
        pytest.skip("analogy_render is not in this build")
    refused = {"init", "search", "feature", "order"}  # the coherent sweep refuses their other values
    chosen = {"passes": 2, "threads": 2, "band": 6}
    values, args = {}, []
    for f in ss.SynthOptions.field_info():
        if f["name"] in refused:
            continue
        v = chosen.get(f["name"], other_value(f))
        values[f["name"]] = v
        args += [f["flag"], _cli(v)]
    ss.write_image(str(tmp_path / "n.exr"), np.ascontiguousarray(gbuffer.normals))
    ss.write_image(str(tmp_path / "m.png"), gbuffer.mask)
    atlas.save(str(tmp_path / "a.json"))
    out = tmp_path / "out.png"
    subprocess.run([app, "--style", str(tmp_path / "a.json"), "--normals", str(tmp_path / "n.exr"), "--mask",
                    str(tmp_path / "m.png"), "--out", str(out)] + args, check=True, capture_output=True)
    gb = ss.GBuffer.load(str(tmp_path / "n.exr"), str(tmp_path / "m.png"), band=6)
    r = ss.synthesize(ss.Atlas.load(str(tmp_path / "a.json")), gb, ss.SynthOptions(**values))
    np.testing.assert_array_equal(r.rgb, ss.load_image(str(out)))
    assert (r.rgb != ss.synthesize(ss.Atlas.load(str(tmp_path / "a.json")), gb, ss.SynthOptions(band=6)).rgb).any()
