"""Rebuild nrlmsis_table.npz: fit the NRLMSIS 2.1 surrogate of `orbit_gym.physics.nrlmsis` to pymsis.

    pip install pymsis            # MIT; it bundles NRL's NRLMSIS 2.1 (academic, non-commercial licence)
    python orbit_gym/physics/data/build_nrlmsis_table.py [--samples 240000] [--seed 2026]             # daily
    python orbit_gym/physics/data/build_nrlmsis_table.py --mode storm [--samples 240000] [--seed 2027]

Each mode rewrites its own arrays of the file and keeps the other's.

Steps (about 5 minutes and 14 GB-free memory on two cores):

1. Draw random points: day of year, UT, longitude uniform; latitude uniform
   in sin(lat); F10.7a uniform in [F107_MIN, F107_MAX], F10.7 within DF_MAX
   of it; daily Ap 40 % uniform in [0, AP_MAX], 60 % log-uniform in [1, AP_MAX].
   NRLMSIS runs in its daily-Ap mode (all seven ap inputs = Ap) on dates of
   2019 (only the day of year enters the model).
2. At each point, NRLMSIS at 16 heights 180-800 km, at 120 km and at 1500 km
   (T_inf). Per point: the Bates profile (T_inf from 1500 km; T_B and sigma
   by Gauss-Newton on the 16 temperatures, which NRLMSIS's profile matches to
   < 4e-5), then per species group (A, p, q) by least squares on the 16 log
   densities (p lightly tied to its diffusive value), and the anomalous-O
   amplitude against a fixed shape (median over 3,000 points, 100-1500 km).
3. The 16 parameters as linear functions of the 6,864 products of spatial and
   temporal basis functions: one least-squares fit (normal equations, columns
   scaled, ridge 1e-8).
4. Check against a fresh, realistic set (|F10.7 - F10.7a| <= 120) at random
   heights 200-700 km and print the error percentiles stored in the file.

Storm time (`--mode storm`): the same, with NRLMSIS in its storm-time mode
(`geomagnetic_activity=-1`) fed seven-entry ap arrays: 70 % real ap histories
from the shipped 3-hourly record at random 3-hour intervals since 1960 (half
of them from intervals whose history holds an ap >= 50), 30 % synthetic ones
(each entry as the daily Ap above). The temporal basis is the storm-time one
(`nrlmsis.storm_temporal_basis`: the geomagnetic functions averaged over the
history with the two decays of `nrlmsis.STORM_DECAYS`); the check uses real
histories, storm intervals included in the same share.
"""

from __future__ import annotations

import argparse
import datetime as dt
import sys
from pathlib import Path
from typing import Any

import numpy as np
from numba import njit

from orbit_gym.physics import nrlmsis as m

HEIGHTS_KM = np.array([180, 200, 225, 250, 275, 300, 350, 400, 450, 500, 550, 600, 650, 700, 750, 800.0])
AO_REF_KM = 550.0
_AMU_G = {  # NRLMSIS output columns (1..9) per group, and the masses [u]
    "heavy": ((1, 28.0134), (2, 31.9988), (6, 39.948), (9, 30.0061)),
    "O": ((3, 15.9994), (7, 14.0067)),
    "He": ((4, 4.0026),),
    "H": ((5, 1.0079),),
}
_P_PRIOR = {"heavy": -1.0, "O": -1.0, "He": -0.62, "H": -0.75}  # -(1 + alpha), thermal diffusion alpha of He, H
_AO_COLUMN = 8


def sample(n: int, rng: np.random.Generator, realistic: bool = False) -> dict[str, np.ndarray]:
    doy = rng.uniform(0.0, 365.25, n)
    lon = rng.uniform(-180.0, 180.0, n)
    lat = np.degrees(np.arcsin(rng.uniform(-1.0, 1.0, n)))
    fa = rng.uniform(m.F107_MIN, m.F107_MAX, n)
    spread = 120.0 if realistic else m.DF_MAX
    f = np.clip(fa + rng.uniform(-spread, spread, n), m.F107_MIN, m.F107_MAX)
    if realistic:
        fa, f = np.clip(fa, 65.0, 300.0), np.clip(f, 65.0, 300.0)
    ap = np.where(rng.random(n) < 0.4, rng.uniform(0.0, m.AP_MAX, n), np.exp(rng.uniform(0.0, np.log(m.AP_MAX), n)))
    return {"doy": doy, "lon": lon, "lat": lat, "f107": f, "f107a": fa, "ap": ap}


def real_ap_histories(n: int, rng: np.random.Generator, storm_share: float = 0.5) -> np.ndarray:
    """(n, 7) ap arrays as NRLMSIS's storm-time mode takes them, at random 3-hour intervals of the shipped
    history since 1960; `storm_share` of them from intervals whose six entries include an ap >= 50."""
    from orbit_gym.physics.nrlmsis import THREE_HOURS, ap_history, daily_indices
    from orbit_gym.physics.space_weather import history
    from orbit_gym.physics.time import seconds_since_j2000

    sw = daily_indices()
    h = history()
    first = int((seconds_since_j2000(dt.date(1960, 1, 1)) - h.first_day_s) // THREE_HOURS)
    last = 8 * sw.shape[1] - 1
    js = np.arange(first, last + 1)
    hist = np.array([ap_history(h.first_day_s + (j + 0.5) * THREE_HOURS, h.first_day_s, sw) for j in js])
    daily = sw[2, js // 8]
    stormy = np.flatnonzero(hist.max(1) >= 50.0)
    n_storm = round(storm_share * n)
    pick = np.concatenate([rng.choice(stormy, n_storm), rng.integers(0, js.size, n - n_storm)])
    return np.clip(np.column_stack([daily[pick], hist[pick]]), 0.0, m.AP_MAX)


def storm_sample(n: int, rng: np.random.Generator, realistic: bool = False) -> dict[str, np.ndarray]:
    """`sample` with seven-entry ap histories ("aps"): 70 % real (`real_ap_histories`), 30 % synthetic
    (`realistic`: all real)."""
    s = sample(n, rng, realistic)
    n_real = n if realistic else int(0.7 * n)
    synthetic = np.column_stack([sample(n - n_real, rng)["ap"] for _ in range(7)]) if n > n_real else np.zeros((0, 7))
    aps = np.concatenate([real_ap_histories(n_real, rng), synthetic])
    s["aps"] = aps[rng.permutation(n)]
    s["ap"] = s["aps"][:, 0]
    return s


def _aps(s: dict[str, np.ndarray]) -> tuple[np.ndarray, int]:
    """The seven-entry ap arrays and pymsis's geomagnetic_activity switch of a sample."""
    if "aps" in s:
        return s["aps"], -1
    return np.repeat(s["ap"][:, None], 7, axis=1), 1


def temporal(s: dict[str, np.ndarray], sl: slice) -> np.ndarray:
    """The sample's temporal basis (daily or storm time)."""
    doy, ut = s["doy"][sl], s["doy"][sl] % 1.0 * 24.0
    if "aps" in s:
        return m.storm_temporal_basis(doy, ut, s["f107"][sl], s["f107a"][sl], s["aps"][sl, 1:])
    return m.temporal_basis(doy, ut, s["f107"][sl], s["f107a"][sl], s["ap"][sl])


def run_msis(s: dict[str, np.ndarray], heights_km: np.ndarray) -> np.ndarray:
    """NRLMSIS 2.1 output (n, len(heights), 11) at the sample points."""
    import pymsis

    n = s["doy"].size
    dates = np.datetime64("2019-01-01T00:00") + (s["doy"] * 86400e6).astype("timedelta64[us]")
    aps, activity = _aps(s)
    return np.stack(
        [
            pymsis.calculate(
                dates,
                s["lon"],
                s["lat"],
                np.full(n, h),
                s["f107"],
                s["f107a"],
                aps,
                geomagnetic_activity=activity,
                version=2.1,
            )
            for h in heights_km
        ],
        axis=1,
    )


@njit(cache=True)
def _geopotential_many(h: np.ndarray, s2: np.ndarray) -> np.ndarray:
    out = np.empty(h.shape)
    for i in range(h.shape[0]):
        for j in range(h.shape[1]):
            out[i, j] = m.geopotential(h[i, j], s2[i])
    return out


@njit(cache=True)
def _bates_many(zeta: np.ndarray, t_inf: np.ndarray, t_b: np.ndarray, sigma: np.ndarray) -> np.ndarray:
    out = np.empty((2, *zeta.shape))
    for i in range(zeta.shape[0]):
        for j in range(zeta.shape[1]):
            out[0, i, j], out[1, i, j] = m.bates_terms(zeta[i, j], t_inf[i], t_b[i], sigma[i])
    return out


def _spatial(lat_deg: np.ndarray, lst_h: np.ndarray) -> np.ndarray:
    return m.spatial_values(np.radians(lat_deg), 2.0 * np.pi * lst_h / 24.0)


def base_zeta(heights_m: np.ndarray, lat_deg: np.ndarray) -> np.ndarray:
    s2 = np.sin(np.radians(lat_deg)) ** 2
    h = np.broadcast_to(heights_m, (lat_deg.size, heights_m.size)).copy()
    base = _geopotential_many(np.full((lat_deg.size, 1), m.ZETA_B_HEIGHT), s2)
    return _geopotential_many(h, s2) - base


def ao_shape(rng: np.random.Generator, n: int = 3000) -> np.ndarray:
    s = sample(n, rng)
    heights = m.AO_H0 / 1e3 + m.AO_DH / 1e3 * np.arange(m.N_AO)
    out = np.nan_to_num(run_msis(s, heights)[:, :, _AO_COLUMN], nan=0.0)  # NRLMSIS gives NaN below ~120 km
    log_ao = np.log(np.maximum(out, 1e-300))
    ref = np.argmin(np.abs(heights - AO_REF_KM))
    return np.maximum(np.median(log_ao - log_ao[:, [ref]], axis=0), -300.0)


def extract(s: dict[str, np.ndarray], out: np.ndarray, shape: np.ndarray, lam: float = 0.05) -> np.ndarray:
    """The 16 profile parameters (n, 16) of each point from NRLMSIS at HEIGHTS_KM, 120 km and 1500 km."""
    nh = HEIGHTS_KM.size
    zeta = base_zeta(HEIGHTS_KM * 1e3, s["lat"])
    temp = out[:, :nh, 10].astype(np.float64)
    t_b, t_inf = out[:, nh, 10].astype(np.float64), out[:, nh + 1, 10].astype(np.float64)
    y = np.log(np.maximum(t_inf[:, None] - temp, 1e-3) / (t_inf - t_b)[:, None])
    sigma = -(y * zeta).sum(1) / (zeta**2).sum(1)
    for _ in range(15):  # Gauss-Newton on (T_B, sigma) with T_inf fixed
        e = np.exp(-sigma[:, None] * zeta)
        r = t_inf[:, None] - (t_inf - t_b)[:, None] * e - temp
        j1, j2 = e, (t_inf - t_b)[:, None] * zeta * e
        a11, a12, a22 = (j1 * j1).sum(1), (j1 * j2).sum(1), (j2 * j2).sum(1)
        b1, b2 = (j1 * r).sum(1), (j2 * r).sum(1)
        det = a11 * a22 - a12 * a12
        t_b = t_b - (a22 * b1 - a12 * b2) / det
        sigma = sigma - (a11 * b2 - a12 * b1) / det
    lg, w = _bates_many(zeta, t_inf, t_b, sigma)
    params = [t_inf, t_b, sigma * (t_inf - t_b) * 1e3]
    for group, columns in _AMU_G.items():
        rho_g = sum(out[:, :nh, c].astype(np.float64) * mass * m.AMU for c, mass in columns)
        yg = np.log(np.maximum(rho_g, 1e-300))
        x = np.stack([np.ones_like(lg), lg, w], axis=2)
        a = np.einsum("nhi,nhj->nij", x, x)
        a[:, 1, 1] += lam
        rhs = np.einsum("nhi,nh->ni", x, yg)
        rhs[:, 1] += lam * _P_PRIOR[group]
        params += list(np.linalg.solve(a, rhs[..., None])[..., 0].T)
    rho = out[:, :nh, 0].astype(np.float64)
    rho_ao = np.maximum(out[:, :nh, _AO_COLUMN].astype(np.float64) * 15.9994 * m.AMU, 1e-300)
    s_fit = np.interp(HEIGHTS_KM * 1e3, m.AO_H0 + m.AO_DH * np.arange(m.N_AO), shape)
    weight = (rho_ao / rho > 1e-3) + 1e-6
    params.append(((np.log(rho_ao) - s_fit) * weight).sum(1) / weight.sum(1))
    return np.stack(params, axis=1)


def design(s: dict[str, np.ndarray], sl: slice) -> np.ndarray:
    lst = (s["doy"][sl] % 1.0 * 24.0 + s["lon"][sl] / 15.0) % 24.0
    spatial = _spatial(s["lat"][sl], lst)
    q = temporal(s, sl)
    return (spatial[:, :, None] * q[:, None, :]).reshape(spatial.shape[0], -1)


def fit(s: dict[str, np.ndarray], params: np.ndarray, chunk: int = 20000) -> np.ndarray:
    n = params.shape[0]
    first = design(s, slice(0, chunk))
    scale = np.sqrt((first * first).mean(0)) + 1e-12
    gram = np.zeros((first.shape[1], first.shape[1]))
    rhs = np.zeros((first.shape[1], params.shape[1]))
    for i in range(0, n, chunk):
        x = (first if i == 0 else design(s, slice(i, i + chunk))) / scale
        gram += x.T @ x
        rhs += x.T @ params[i : i + chunk]
        print(f"  design rows {min(i + chunk, n)}/{n}", file=sys.stderr)
    gram[np.diag_indices_from(gram)] += 1e-8 * n
    w = np.linalg.solve(gram, rhs) / scale[:, None]
    return w.reshape(m.N_SPATIAL, -1, m.N_OUT)


def check(w: np.ndarray, shape: np.ndarray, rng: np.random.Generator, n: int = 20000) -> dict[str, float]:
    """Percentiles of |rho / NRLMSIS - 1| at random realistic points, heights 200-700 km."""
    import pymsis

    storm = w.shape[1] == m.N_TEMPORAL_STORM
    s = (storm_sample if storm else sample)(n, rng, realistic=True)
    alt = rng.uniform(200.0, 700.0, n)
    dates = np.datetime64("2019-01-01T00:00") + (s["doy"] * 86400e6).astype("timedelta64[us]")
    aps, activity = _aps(s)
    ref = pymsis.calculate(
        dates, s["lon"], s["lat"], alt, s["f107"], s["f107a"], aps, geomagnetic_activity=activity, version=2.1
    )[:, 0]
    lst = (s["doy"] % 1.0 * 24.0 + s["lon"] / 15.0) % 24.0
    spatial = _spatial(s["lat"], lst)
    p = np.einsum("ns,sqi,nq->ni", spatial, w, temporal(s, slice(None)), optimize=True)
    s2 = np.sin(np.radians(s["lat"])) ** 2
    row = np.concatenate([np.zeros(m.N_COEF), shape])
    rho = np.array([m.profile_density(alt[i] * 1e3, s2[i], p[i], row, m.N_COEF) for i in range(n)])
    err = np.abs(rho / ref - 1.0)
    return {f"p{q}": float(np.percentile(err, q)) for q in (50, 90, 99)} | {"max": float(err.max())}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--mode", choices=("daily", "storm"), default="daily")
    ap.add_argument("--samples", type=int, default=240000)
    ap.add_argument("--seed", type=int, default=None, help="default 2026 (daily), 2027 (storm)")
    ap.add_argument("--out", type=Path, default=m.DATA_FILE)
    args = ap.parse_args(argv)
    import pymsis

    storm = args.mode == "storm"
    seed = args.seed if args.seed is not None else (2027 if storm else 2026)
    rng = np.random.default_rng(seed)
    kept: dict[str, Any] = {}
    if args.out.exists():
        with np.load(args.out) as d:
            kept = {k: np.asarray(d[k]) for k in d.files}
    if storm:
        shape = kept["ao_shape"]  # the daily fit's anomalous-O shape serves both
    else:
        print("anomalous-O shape ...", file=sys.stderr)
        shape = ao_shape(rng)
    print(f"NRLMSIS ({args.mode}) at {args.samples} points ...", file=sys.stderr)
    s = (storm_sample if storm else sample)(args.samples, rng)
    out = run_msis(s, np.concatenate([HEIGHTS_KM, [m.ZETA_B_HEIGHT / 1e3, 1500.0]]))
    params = extract(s, out, shape)
    del out
    print("fitting ...", file=sys.stderr)
    w = fit(s, params)
    stats = check(w, shape, rng)
    print(f"check against NRLMSIS 2.1 ({args.mode}), 20,000 random points 200-700 km:", stats, file=sys.stderr)
    source = f"fit to NRLMSIS 2.1 via pymsis {pymsis.__version__}, {args.samples} points, seed {seed}"
    checked = np.array([stats["p50"], stats["p90"], stats["p99"], stats["max"]])
    if storm:
        # float32 (relative error 6e-8, far below the fit's) keeps the package data small
        kept |= {
            "W_storm": w.astype(np.float32),
            "storm_decays": np.array(m.STORM_DECAYS),
            "storm_source": source,
            "storm_check": checked,
        }
    else:
        kept |= {"W": w, "ao_shape": shape, "source": source, "check": checked}
    kept["created"] = np.array(dt.date.today().isoformat())
    args.out.parent.mkdir(parents=True, exist_ok=True)
    tmp = args.out.with_suffix(".tmp.npz")
    np.savez_compressed(tmp, **kept)
    tmp.replace(args.out)  # nothing half-written
    print(f"wrote {args.out} ({args.out.stat().st_size / 1e6:.2f} MB)", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
