"""Detectors and the Cramer-Rao bound through the Python module, against truth and the C++ tool."""
import json
import subprocess

import numpy as np
import pytest

import beamguide


def test_detectors_find_a_rendered_spot_within_three_sigma():
    # 20 frames, spot at random sub-pixel positions: every estimate within 3
    # of its own reported standard deviations (and of the CRLB) of the truth
    rng = np.random.default_rng(3)
    for name in ("cog", "gauss-mle"):
        det = beamguide.Detector(name)
        for k in range(20):
            u, v = 64 + rng.uniform(-10, 10), 64 + rng.uniform(-10, 10)
            image, truth = beamguide.render(u, v, seed=11, index=k)
            det.reset()
            m = det.detect(image)
            assert m["found"], (name, k, m["status"])
            assert m["sigma_u_px"] > 0 and m["sigma_v_px"] > 0
            assert abs(m["u_px"] - truth["u_px"]) < 3 * m["sigma_u_px"], (name, k, m, truth)
            assert abs(m["v_px"] - truth["v_px"]) < 3 * m["sigma_v_px"], (name, k, m, truth)


def test_detect_takes_uint8_uint16_float_and_strided_arrays_alike():
    image, truth = beamguide.render(40.3, 70.6, seed=5)
    ref = beamguide.detect(image, "cog")
    assert ref["found"]
    # a view into a larger array (row stride != width) gives the same numbers
    big = np.zeros((200, 300), dtype=np.uint16)
    big[10:138, 20:148] = image
    view = big[10:138, 20:148]
    assert not view.flags["C_CONTIGUOUS"]
    m = beamguide.detect(view, "cog")
    assert (m["u_px"], m["v_px"]) == (ref["u_px"], ref["v_px"])
    # float counts are rounded to ADU: same frame, same result
    m = beamguide.detect(image.astype(np.float32), "cog")
    assert (m["u_px"], m["v_px"]) == (ref["u_px"], ref["v_px"])
    # 8-bit data
    m = beamguide.detect((image >> 4).astype(np.uint8), "cog")
    assert m["found"] and abs(m["u_px"] - truth["u_px"]) < 0.2


def test_batch_over_a_stack_equals_frame_by_frame():
    frames = np.stack([beamguide.render(60 + 0.3 * k, 62, seed=2, index=k)[0] for k in range(8)])
    batch = beamguide.detect(frames, "gauss-mle")
    det = beamguide.Detector("gauss-mle")
    one = [det.detect(f) for f in frames]
    assert batch["u_px"].shape == (8,)
    np.testing.assert_array_equal(batch["u_px"], [m["u_px"] for m in one])
    np.testing.assert_array_equal(batch["found"], [m["found"] for m in one])


def test_render_is_a_pure_function_of_seed_and_index():
    a, ta = beamguide.render(50.5, 60.25, seed=9, index=4)
    b, _ = beamguide.render(50.5, 60.25, seed=9, index=4)
    c, _ = beamguide.render(50.5, 60.25, seed=9, index=5)
    assert a.dtype == np.uint16 and a.shape == (128, 128)
    np.testing.assert_array_equal(a, b)
    assert (a != c).any()
    assert ta["u_px"] == pytest.approx(50.5, abs=1e-9) and ta["v_px"] == pytest.approx(60.25, abs=1e-9)
    # the camera's keys pass through as a dict
    small, _ = beamguide.render(20, 20, params={"camera": {"width_px": 64, "height_px": 48}})
    assert small.shape == (48, 64)


def test_crlb_equals_the_tools_value(cli):
    args = dict(sigma_px=1.7, signal_e=2500.0, background_e=12.0, read_noise_e=3.0, u_px=10.25, v_px=9.5)
    py = beamguide.crlb(**args)
    out = subprocess.run([cli, "crlb", "--json"] + [f"--{k.replace('_', '-')}={v}" for k, v in args.items()],
                         check=True, capture_output=True, text=True).stdout
    tool = json.loads(out)
    for key in ("sd_u_px", "sd_v_px", "sd_signal_e", "sd_background_e"):
        assert py[key] == pytest.approx(tool[key], rel=1e-12), key
    # and the bound behaves like one: four times the signal, half the spread (no background)
    lo = beamguide.crlb(1.5, 1000.0, 0.0, 0.0, noise="poisson")["sd_u_px"]
    hi = beamguide.crlb(1.5, 4000.0, 0.0, 0.0, noise="poisson")["sd_u_px"]
    assert hi == pytest.approx(lo / 2, rel=0.02)


def test_errors_carry_the_tools_message(cli):
    with pytest.raises(beamguide.ConfigError, match="unknown spot detector 'nope'"):
        beamguide.Detector("nope")
    with pytest.raises(ValueError, match="cog"):
        beamguide.Detector("cog", params={"no_such_key": 1})
    with pytest.raises(beamguide.InputError, match="2-D"):
        beamguide.detect(np.zeros((3, 4, 5, 6), dtype=np.uint16))
    with pytest.raises(OSError, match="normalised"):
        beamguide.detect(np.random.default_rng(0).random((32, 32)))
    with pytest.raises(beamguide.ConfigError):
        beamguide.crlb(-1.0, 1000.0, 1.0, 1.0)
