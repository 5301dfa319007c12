"""Checks of reference/paper_values.json against the paper (pytest, stdlib)."""

import json
import math
import os
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import load_reference as lr  # noqa: E402

VOID_RATIOS = [0.213, 0.286, 0.287, 0.297, 0.330, 0.432, 0.549, 0.775]


def _paper_text():
    """The paper text if it can be found (it lives outside reference/)."""
    cands = [os.environ.get("CEMCD_PAPER", ""),
             os.path.join(HERE, "..", "shared", "paper", "cemented-granular-I.txt"),
             os.path.join(HERE, "..", "..", "shared", "paper", "cemented-granular-I.txt")]
    for c in cands:
        if c and os.path.isfile(c):
            with open(c, encoding="utf-8") as f:
                return f.read()
    return None


@pytest.fixture(scope="module")
def ref():
    return lr.load()


def v(id_):
    return lr.get(id_)["value"]


def test_files_validate():
    assert lr.validate() == []


def test_main_prints_count(capsys):
    assert lr.main(["load_reference.py"]) == 0
    out = capsys.readouterr().out
    assert "entries valid" in out


def test_every_group_present(ref):
    groups = {lr.group(i) for i in ref}
    for g in ("table1", "construction", "densification", "k0", "yield", "steady",
              "band", "inertia", "compactness"):
        assert g in groups


def test_validator_rejects_bad_entries(tmp_path):
    good = lr.get("table1_h_initial")
    bad = [dict(good), dict(good)]                        # duplicate id
    bad.append(dict(good, id="table1_x", kind="guess"))   # bad kind
    bad.append(dict(good, id="table1_y", value=float("inf")))
    bad.append(dict(good, id="Table1_Z"))                 # not snake_case
    bad.append(dict(good, id="table1_w", kind="qualitative"))  # value must be null
    bad.append({"id": "table1_v"})                        # missing fields
    p = tmp_path / "bad.json"
    p.write_text(json.dumps(bad, allow_nan=True))
    errs = lr.validate(str(p), open_path=str(tmp_path / "none.json"))
    text = "\n".join(errs)
    assert "duplicate id" in text
    assert "kind 'guess'" in text
    assert "not finite" in text
    assert "snake_case" in text
    assert "value null" in text
    assert "missing field" in text


def test_get_unknown_raises():
    with pytest.raises(KeyError):
        lr.get("no_such_entry")


# --- Table I -----------------------------------------------------------------

def test_table1():
    assert v("table1_h_initial") == 0.1
    assert v("table1_h_residual") == 0.0
    assert v("table1_sigma_a_initial") == 30e3
    assert v("table1_sigma_a_residual") == 0.0
    assert v("table1_mu_s_initial") == 0.3
    assert v("table1_mu_s_residual") == 0.3
    assert v("table1_mu_r_initial") == 0.0167
    assert v("table1_mu_r_residual") == 0.0
    assert v("table1_stress_scale_h_sigma_a") == pytest.approx(
        v("table1_h_initial") * v("table1_sigma_a_initial"))


def test_mu_r_is_h_over_6():
    # Eq. 7 (M_max = h l (f_n + f_a)/6) and Eq. 8 (mu_r l (f_n + f_a)).
    e = lr.get("table1_mu_r_initial")
    assert abs(e["value"] - v("table1_h_initial") / 6) <= e["tolerance"]


# --- construction / model ----------------------------------------------------

def test_construction():
    assert v("construction_n_disks") == 10000
    assert v("construction_d_mean") == 0.01
    assert v("construction_diameter_range") == [0.4, 1.6]
    assert v("construction_grid_nodes") == [100, 100]
    assert v("construction_grid_spacing") == 1.6
    assert v("construction_initial_speed") == [0.0, 0.01]
    assert v("construction_f_a_per_l") == 3000.0
    assert v("construction_mu_s") == 0.3
    assert v("construction_mu_r") == 0.0
    assert v("model_delta_c") == 0.005
    assert v("model_omega") == 0.005
    assert v("model_gravity") == 0.0
    assert v("model_restitution") == [0.0, 0.0]
    # construction f_a/l equals the shear-test stress scale h*sigma_a
    assert v("construction_f_a_per_l") == pytest.approx(v("table1_stress_scale_h_sigma_a"))


def test_construction_geometry_derivations():
    lo, hi = v("construction_diameter_range")
    d2 = (lo + hi) ** 2 / 4 + (hi - lo) ** 2 / 12            # <d^2>/<d>^2 = 1.12
    assert d2 == pytest.approx(1.12)
    width = v("construction_grid_nodes")[0] * v("construction_grid_spacing")
    assert width == pytest.approx(v("construction_box_width"))
    area = v("construction_n_disks") * math.pi / 4 * d2
    e0 = width * width / area - 1
    e = lr.get("construction_initial_void_ratio")
    assert abs(e0 - e["value"]) <= e["tolerance"]


# --- densification / compactness --------------------------------------------

def test_void_ratios():
    assert v("compactness_void_ratios") == VOID_RATIOS
    assert v("compactness_void_ratio_range") == [min(VOID_RATIOS), max(VOID_RATIOS)]
    assert v("compactness_n_void_ratios_listed") == len(VOID_RATIOS) == 8
    assert v("compactness_n_samples_stated") == 9        # the paper's inconsistency
    assert v("densification_reference_sigma_star") == 0.01


# --- K0 / yield / steady / band ----------------------------------------------

def test_protocol_sigma_values():
    assert v("k0_n_sigma_star") == 18
    assert v("k0_sigma_star_range") == [-0.12, 0.4]
    assert v("yield_fig11_sigma_star") == [-0.1, 0.0, 0.1, 0.2]
    assert v("yield_n_tests") == 8
    assert v("steady_sigma_star") == [0.02, 0.08, 0.15, 0.3]
    assert v("band_n_tests") == 8
    assert v("shear_gamma_max") == 2.5
    assert v("shear_v_wall_rule") == 0.01


def test_thresholds_and_bands():
    assert v("k0_transition_p_star") == 0.2
    assert v("yield_dilatant_p_star_limit") == 0.02
    assert v("yield_normality_deviation_max") == 20.0
    assert lr.get("yield_normality_deviation_max")["unit"] == "deg"
    assert v("band_thickness_min") == 10.0
    assert v("band_thickness_max") == 60.0
    t = lr.get("steady_confinement_damage_threshold")
    assert (t["min"], t["max"]) == (0.15, 0.3)
    assert lr.get("band_localized_low_sigma")["conditions"]["sigma_star"] == [0.02, 0.08]
    assert lr.get("band_homogeneous_high_sigma")["conditions"]["sigma_star"] == [0.15, 0.3]


# --- inertia -----------------------------------------------------------------

def test_inertia_range():
    assert v("inertia_number_at_0p02") == 6e-4
    assert v("inertia_number_at_0p4") == 1.6e-4
    assert lr.get("inertia_number_at_0p02")["conditions"] == {"sigma_star": 0.02}
    assert lr.get("inertia_number_at_0p4")["conditions"] == {"sigma_star": 0.4}
    assert v("inertia_number_range") == [1.6e-4, 6e-4]
    assert lr.get("inertia_quasistatic")["max"] == 1.0


def test_inertia_consistent_with_band_thickness():
    # With v_wall = c sqrt(sigma/rho), Eq. 16 gives I = c <d> / H.
    c = v("shear_v_wall_rule")
    for i_id, h_id in (("inertia_number_at_0p02", "band_thickness_at_0p02_from_inertia"),
                       ("inertia_number_at_0p4", "band_thickness_at_0p4_from_inertia")):
        h = lr.get(h_id)
        assert c / v(i_id) == pytest.approx(h["value"], abs=0.05)
        lo = v("band_thickness_min") - lr.get("band_thickness_min")["tolerance"]
        hi = v("band_thickness_max") + lr.get("band_thickness_max")["tolerance"]
        assert lo <= h["value"] <= hi


# --- structure / open choices --------------------------------------------------

def test_kinds_and_values():
    for e in lr.load().values():
        if e["kind"] == "qualitative":
            assert e["value"] is None
        else:
            assert e["value"] is not None and e["unit"]


def test_open_choices():
    op = lr.load_open()
    for k in ("open_v_wall_units", "open_fig19_nine_vs_eight",
              "open_densification_sigma_per_sample", "open_cohesionless_reference_values"):
        assert k in op
    assert "0.01 sqrt(sigma_wall/rho)" in op["open_v_wall_units"]["spec_choice"]


# --- against the paper text (skipped when the text is not reachable) ----------

@pytest.mark.parametrize("snippet", [
    "0.213, 0.286, 0.287, 0.297, 0.330, 0.432, 0.549, and 0.775",
    "nine samples",
    "18 different dimensionless vertical stresses",
    "ranging from -0.12 to 0.4",
    "I = 6 \\times 10^{-4}",
    "I = 1, 6 \\times 10^{-4}",
    "v_{wall} = (10^{-2} / \\langle d \\rangle)",
    "approximately $10 \\langle d \\rangle",
    "\\approx 60 \\langle d \\rangle",
    "as much as 20°",
    "p^* \\leq 0.2",
    "p^* \\leq 0.02",
    "\\sigma_{wall}^* = 0.01",
    "0.02, 0.08, 0.15, and 0.3",
    "$-0.1, 0, 0.1$, and 0.2",
    "\\Omega=0.005\\ell",
    "f_a=3\\ell$ kPa",
    "10 000 disks",
    "\\gamma = x_{wall}/y_{wall} \\approx 2.5",
    "μ_r\t0.0167\t0",
    "σ_a\t30 kPa\t0",
])
def test_snippets_in_paper(snippet):
    text = _paper_text()
    if text is None:
        pytest.skip("paper text not found (set CEMCD_PAPER)")
    assert snippet in text
