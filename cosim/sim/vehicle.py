"""The Host's car: a dynamic bicycle model with four wheel speeds, engine, gearbox and brakes.

Pure module (no SUMO, no I/O). Effectors as in TORCS (see cosim.sim.state.HostCommand). The car is
REAR-wheel drive (open differential, equal torque to the two rear wheels). Body velocities are
at the CoG in the body frame (x forward, y left); the state's pose is the geometric centre of the
body rectangle. Tyres: combined-slip "magic formula" on normalised slips (longitudinal slip ratio
/ slip_peak, tan(slip angle) / slip_angle_peak), so a locked or spinning wheel loses side grip.
Low speed blends to the kinematic bicycle so the model is stable from 0 m/s.

Cost (this machine, CPython 3.11, timeit min of 7x5000): step(dt_s=1/30) = 7 substeps of
4.76 ms ~ 35 us (up to ~50 us with both cores busy); budget 60 us.
"""

from __future__ import annotations

import math
from bisect import bisect_right
from dataclasses import dataclass

from cosim.config.io import param
from cosim.sim.state import HostCommand

_RPM_PER_RADPS = 30.0 / math.pi
_G_MPS2 = 9.81


@dataclass(frozen=True, slots=True)
class CarParams:
    """The Host's car; every key has a physical range, and __post_init__ checks the relations
    between keys (axle positions, rpm order, the torque curve) that the model relies on."""

    mass_kg: float = param(1400.0, "mid-size saloon with driver", min=100, max=50_000)
    yaw_inertia_kgm2: float = param(
        2300.0, "~ m * (0.48 * wheelbase)^2, typical saloon", min=10, max=1e6
    )
    wheelbase_m: float = param(2.70, "mid-size saloon", min=0.5, max=20)
    cog_to_front_axle_m: float = param(
        1.22, "55 % static load on the front axle; below wheelbase_m", min=0.05, max=20
    )
    cog_height_m: float = param(0.50, "saloon CoG; sets longitudinal load transfer", min=0, max=5)
    track_m: float = param(
        1.55, "gives the yaw moment of unequal left/right wheel forces", min=0.3, max=5
    )
    length_m: float = param(
        4.5, "body rectangle (matches the SUMO vType of the Host)", min=0.5, max=25
    )
    width_m: float = param(1.8, "body rectangle", min=0.3, max=5)
    front_overhang_m: float = param(
        0.90,
        "front bumper to front axle; equal overhangs (overhang + wheelbase <= length)",
        min=0,
        max=10,
    )
    wheel_radius_m: float = param(0.31, "205/55 R16", min=0.1, max=2)
    wheel_inertia_kgm2: float = param(1.2, "wheel + tyre + brake disc", min=0.01, max=100)
    driveline_inertia_kgm2: float = param(
        1.0, "engine/gearbox, lumped per driven wheel, constant", min=0.01, max=100
    )
    mu: float = param(1.0, "peak road-tyre friction coefficient, dry asphalt", min=0.05, max=3)
    slip_peak: float = param(0.12, "slip ratio of peak longitudinal force", min=0.01, max=1)
    slip_angle_front_rad: float = param(
        0.16, "slip angle of peak side force, front tyres (~9 deg)", min=0.01, max=1
    )
    slip_angle_rear_rad: float = param(
        0.11, "rear stiffer: with front_side_grip ~1.5 deg/g understeer", min=0.01, max=1
    )
    front_side_grip: float = param(
        0.90,
        "front side-force factor (friction ellipse): lumps front-biased roll stiffness and "
        "load-sensitive tyres, so the car ploughs (not spins) past the limit",
        min=0.1,
        max=2,
    )
    tyre_shape: float = param(
        1.5, "magic-formula C: locked/spinning wheel keeps ~0.78 mu", min=1.05, max=2
    )
    slip_min_speed_mps: float = param(
        1.0, "floor of the slip denominator: finite slip at 0 m/s", min=0.01, max=10
    )
    kinematic_below_mps: float = param(
        1.0, "purely kinematic bicycle below this speed", min=0, max=20
    )
    dynamic_above_mps: float = param(
        3.0, "purely dynamic bicycle above this speed (> kinematic_below_mps)", min=0.1, max=50
    )
    steer_lock_rad: float = param(
        0.366, "the paper's steer_Lock: road-wheel angle at steer = 1", min=0.01, max=1.5
    )
    steer_lag_s: float = param(
        0.08, "first-order steering-rack lag: fast but not instantaneous", min=1e-3, max=2
    )
    idle_rpm: float = param(800.0, "engine idle", min=100, max=5000)
    redline_rpm: float = param(7000.0, "fuel cut above this", min=1000, max=20_000)
    launch_rpm: float = param(
        3000.0,
        "clutch-slip engine speed at full throttle from rest (idle_rpm..redline_rpm)",
        min=100,
        max=20_000,
    )
    torque_rpm: tuple[float, ...] = param(
        (800.0, 1500.0, 2500.0, 3500.0, 4500.0, 5500.0, 6500.0, 7000.0),
        "rpm knots of the full-throttle torque curve (a 2-litre petrol engine), increasing",
        min=0,
        max=30_000,
    )
    torque_nm: tuple[float, ...] = param(
        (125.0, 155.0, 185.0, 198.0, 200.0, 192.0, 170.0, 150.0),
        "N m of full-throttle torque at each torque_rpm knot (2 l)",
        min=0,
        max=5000,
    )
    friction_nm: float = param(
        12.0, "engine drag torque at 0 rpm (engine braking)", min=0, max=1000
    )
    friction_nm_per_rpm: float = param(0.003, "engine drag growth with rpm", min=0, max=1)
    gear_ratios: tuple[float, ...] = param(
        (4.17, 2.34, 1.52, 1.14, 0.87, 0.69), "ZF 6HP automatic", min=0.1, max=20
    )
    final_drive: float = param(3.64, "differential ratio (BMW 3-series class)", min=0.5, max=20)
    driveline_efficiency: float = param(
        0.90, "gearbox + differential losses under drive", min=0.1, max=1
    )
    upshift_rpm_light: float = param(
        3000.0, "upshift rpm at accel = 0 (economy)", min=500, max=20_000
    )
    upshift_rpm_full: float = param(
        6500.0, "upshift rpm at accel = 1 (just below redline)", min=500, max=20_000
    )
    downshift_rpm_light: float = param(
        1500.0, "downshift rpm at accel <= 0.5 (below upshift_rpm_light)", min=100, max=20_000
    )
    downshift_rpm_full: float = param(
        2500.0, "downshift rpm at accel = 1 (kick-down; below upshift_rpm_full)", min=100,
        max=20_000,
    )  # fmt: skip
    shift_interval_s: float = param(0.4, "minimum time between shifts: no hunting", min=0, max=10)
    brake_torque_max_nm: float = param(
        6000.0, "all four wheels at brake = 1: enough to lock them", min=0, max=100_000
    )
    brake_front_share: float = param(
        0.68, "front bias: rear stays below its grip at moderate brake", min=0, max=1
    )
    drag_area_m2: float = param(0.66, "Cd 0.30 x frontal area 2.2 m^2", min=0, max=20)
    air_density_kgpm3: float = param(1.2, "sea level", min=0, max=5)
    rolling_coeff: float = param(0.012, "passenger tyre on asphalt", min=0, max=0.5)
    max_substep_s: float = param(
        0.005, "substep ceiling: wheel update is semi-implicit, body explicit", min=1e-4,
        max=0.05,
    )  # fmt: skip

    def __post_init__(self) -> None:
        rpm = self.torque_rpm
        for key, ok, why in (
            ("cog_to_front_axle_m", self.cog_to_front_axle_m < self.wheelbase_m,
             f"{self.cog_to_front_axle_m:g} m is not shorter than wheelbase_m "
             f"({self.wheelbase_m:g} m)"),
            ("front_overhang_m", self.front_overhang_m + self.wheelbase_m <= self.length_m,
             f"{self.front_overhang_m:g} m + wheelbase_m {self.wheelbase_m:g} m is longer "
             f"than length_m ({self.length_m:g} m)"),
            ("dynamic_above_mps", self.dynamic_above_mps > self.kinematic_below_mps,
             f"{self.dynamic_above_mps:g} m/s is not above kinematic_below_mps "
             f"({self.kinematic_below_mps:g} m/s)"),
            ("redline_rpm", self.redline_rpm > self.idle_rpm,
             f"{self.redline_rpm:g} is not above idle_rpm ({self.idle_rpm:g})"),
            ("launch_rpm", self.idle_rpm <= self.launch_rpm <= self.redline_rpm,
             f"{self.launch_rpm:g} is not between idle_rpm and redline_rpm "
             f"({self.idle_rpm:g}..{self.redline_rpm:g})"),
            ("downshift_rpm_light", self.downshift_rpm_light < self.upshift_rpm_light,
             f"{self.downshift_rpm_light:g} is not below upshift_rpm_light "
             f"({self.upshift_rpm_light:g})"),
            ("downshift_rpm_full", self.downshift_rpm_full < self.upshift_rpm_full,
             f"{self.downshift_rpm_full:g} is not below upshift_rpm_full "
             f"({self.upshift_rpm_full:g})"),
            ("torque_rpm", len(rpm) >= 1 and all(a < b for a, b in zip(rpm, rpm[1:])),
             "expected at least one knot, in increasing order"),
            ("torque_nm", len(self.torque_nm) == len(rpm),
             f"{len(self.torque_nm)} values for {len(rpm)} torque_rpm knots"),
            ("gear_ratios", len(self.gear_ratios) >= 1, "expected at least one gear"),
        ):  # fmt: skip
            if not ok:
                raise ValueError(f"{key}: {why}")


@dataclass(frozen=True, slots=True)
class CarState:
    x_m: float  # geometric centre of the body, world frame
    y_m: float
    yaw_rad: float  # counter-clockwise from +x, in (-pi, pi]
    vx_mps: float  # body-frame velocity of the CoG, forward
    vy_mps: float  # body-frame velocity of the CoG, left
    yaw_rate_radps: float
    omega_fl_radps: float  # wheel angular speeds: front-left, front-right, rear-left, rear-right
    omega_fr_radps: float
    omega_rl_radps: float
    omega_rr_radps: float
    gear: int  # 1..len(gear_ratios)
    engine_rpm: float
    steer_rad: float  # actual road-wheel angle (after the rack lag), positive left
    ax_mps2: float  # last (tyre + drag force) / mass along body x: drives the load transfer
    since_shift_s: float  # time since the last gearshift
    wheel_radius_m: float  # copied from CarParams so the TORCS-style sensors need no params

    @property
    def speed_mps(self) -> float:
        """LONGITUDINAL speed of the CoG (TORCS speed_x), the one A5/A7 compare wheels with."""
        return self.vx_mps

    @property
    def ground_speed_mps(self) -> float:
        return math.hypot(self.vx_mps, self.vy_mps)

    @property
    def driven_wheels_speed_mps(self) -> float:
        """Mean circumferential speed of the two driven (rear) wheels."""
        return 0.5 * (self.omega_rl_radps + self.omega_rr_radps) * self.wheel_radius_m

    @property
    def avg_wheels_speed_mps(self) -> float:
        w = self.omega_fl_radps + self.omega_fr_radps + self.omega_rl_radps + self.omega_rr_radps
        return 0.25 * w * self.wheel_radius_m

    @property
    def slowest_wheel_speed_mps(self) -> float:
        """Circumferential speed of the slowest wheel: the first to lock under braking."""
        w = min(self.omega_fl_radps, self.omega_fr_radps, self.omega_rl_radps, self.omega_rr_radps)
        return w * self.wheel_radius_m

    @property
    def rpm(self) -> float:
        return self.engine_rpm


def _wrap(a_rad: float) -> float:
    a = math.atan2(math.sin(a_rad), math.cos(a_rad))
    return math.pi if a <= -math.pi else a  # (-pi, pi], not [-pi, pi]


def _cog_ahead_of_centre_m(p: CarParams) -> float:
    # The ONE centre <-> CoG conversion: CoG lies this far ahead of the centre along body x.
    return 0.5 * p.length_m - p.front_overhang_m - p.cog_to_front_axle_m


def gear_for_speed(p: CarParams, speed_mps: float) -> int:
    """Gear the automatic settles in when cruising (accel <= 0.5): highest gear above the
    downshift rpm, with 5 % margin (ratio steps <= 1.78 keep it below upshift_rpm_light)."""
    w = abs(speed_mps) / p.wheel_radius_m * p.final_drive * _RPM_PER_RADPS
    for g in range(len(p.gear_ratios), 1, -1):
        if w * p.gear_ratios[g - 1] >= 1.05 * p.downshift_rpm_light:
            return g
    return 1


def rpm_for_speed(p: CarParams, speed_mps: float, gear: int | None = None) -> float:
    """Engine rpm at that speed in `gear` (default: gear_for_speed); never below idle (the
    clutch slips). Not capped at the redline. A4's allowed_rpm: pass state.gear."""
    g = gear_for_speed(p, speed_mps) if gear is None else gear
    w = abs(speed_mps) / p.wheel_radius_m * p.gear_ratios[g - 1] * p.final_drive
    return max(p.idle_rpm, w * _RPM_PER_RADPS)


def initial_state(
    p: CarParams, x_m: float, y_m: float, yaw_rad: float, speed_mps: float = 0.0
) -> CarState:
    om = speed_mps / p.wheel_radius_m
    return CarState(
        x_m,
        y_m,
        _wrap(yaw_rad),
        speed_mps,
        0.0,
        0.0,
        om,
        om,
        om,
        om,
        gear_for_speed(p, speed_mps),
        rpm_for_speed(p, speed_mps),
        0.0,
        0.0,
        1e9,
        p.wheel_radius_m,
    )


def _engine_torque_nm(p: CarParams, rpm: float) -> float:
    rs, ts = p.torque_rpm, p.torque_nm
    i = bisect_right(rs, rpm)
    if i == 0:
        return ts[0]
    if i == len(rs):
        return ts[-1]
    r0, r1 = rs[i - 1], rs[i]
    return ts[i - 1] + (ts[i] - ts[i - 1]) * (rpm - r0) / (r1 - r0)


def _wheel(om, u, du, w, fz, t_drive, t_brake, inertia, tyre):
    """One wheel, one substep: semi-implicit spin update with the tyre's secant stiffness
    frozen (stable for any stiffness), then the tyre forces (wheel frame) at the new spin.
    u, w: wheel-frame ground velocity of the contact patch (forward, left) at the start;
    du: predicted change of u over the substep. The secant comes from the consistent start
    state, the force from the consistent end state: otherwise slip lags or leads by h*ax
    and the force overshoots the peak. tyre: (h, p_r, inv_kp, inv_ap, vmin, mu, c, b, side),
    side the side-force factor (friction ellipse); one tuple, not nine arguments, a call (28
    calls a step: the unpacking here is cheaper than the caller's)."""
    h, p_r, inv_kp, inv_ap, vmin, mu, c, b, side = tyre
    den = abs(u)
    if den < vmin:
        den = vmin
    sx = (om * p_r - u) / den * inv_kp
    sy = w / den * inv_ap
    sig = math.sqrt(sx * sx + sy * sy)
    fmax = mu * fz
    ksec = fmax * c * b if sig < 1e-6 else fmax * math.sin(c * math.atan(b * sig)) / sig
    kx = ksec * inv_kp / den  # Fx = kx * (om * r - u)
    a = h / inertia
    denom = 1.0 + a * p_r * p_r * kx
    u += du
    om1 = (om + a * (t_drive + p_r * kx * u)) / denom
    db = a * t_brake / denom  # brake + rolling resistance: friction torques, never reverse om
    if om1 > db:
        om1 -= db
    elif om1 < -db:
        om1 += db
    else:
        om1 = 0.0
    return om1, kx * (om1 * p_r - u), -side * ksec * sy


def step(p: CarParams, s: CarState, command: HostCommand, dt_s: float) -> CarState:
    """Advance by dt_s (any size; subdivided into substeps <= p.max_substep_s)."""
    steer = min(1.0, max(-1.0, command.steer))
    accel = min(1.0, max(0.0, command.accel))
    brake = min(1.0, max(0.0, command.brake))
    n = max(1, math.ceil(dt_s / p.max_substep_s - 1e-9))
    h = dt_s / n
    m, r_w, big_l = p.mass_kg, p.wheel_radius_m, p.wheelbase_m
    a_f = p.cog_to_front_axle_m
    b_r = big_l - a_f
    ht = 0.5 * p.track_m

    # Automatic gearbox, once per call, scheduled on vehicle speed (as a TCU does), not on the
    # driven wheels: a spinning or locked wheel must not make it hunt.
    gear, since = s.gear, s.since_shift_s + dt_s
    rpm_w = max(0.0, s.vx_mps) / p.wheel_radius_m * p.final_drive * _RPM_PER_RADPS
    up = p.upshift_rpm_light + accel * (p.upshift_rpm_full - p.upshift_rpm_light)
    down = p.downshift_rpm_light + max(0.0, 2.0 * accel - 1.0) * (
        p.downshift_rpm_full - p.downshift_rpm_light
    )
    ratios = p.gear_ratios
    if since >= p.shift_interval_s:
        if gear < len(ratios) and rpm_w * ratios[gear - 1] > up:
            gear, since = gear + 1, 0.0
        elif gear > 1 and rpm_w * ratios[gear - 1] < down and rpm_w * ratios[gear - 2] < up:
            gear, since = gear - 1, 0.0
    ratio = ratios[gear - 1] * p.final_drive
    rpm_per_radps = ratio * _RPM_PER_RADPS
    clutch_rpm = p.idle_rpm + accel * (p.launch_rpm - p.idle_rpm)

    psi = s.yaw_rad
    off = _cog_ahead_of_centre_m(p)
    x = s.x_m + off * math.cos(psi)
    y = s.y_m + off * math.sin(psi)
    vx, vy, yr = s.vx_mps, s.vy_mps, s.yaw_rate_radps
    om_fl, om_fr = s.omega_fl_radps, s.omega_fr_radps
    om_rl, om_rr = s.omega_rl_radps, s.omega_rr_radps
    delta, ax = s.steer_rad, s.ax_mps2
    delta_cmd = steer * p.steer_lock_rad
    lag = 1.0 - math.exp(-h / p.steer_lag_s)
    tb_f = 0.5 * brake * p.brake_torque_max_nm * p.brake_front_share
    tb_r = 0.5 * brake * p.brake_torque_max_nm - tb_f
    crr_r = p.rolling_coeff * r_w
    fz_f0, fz_r0 = 0.5 * m * _G_MPS2 * b_r / big_l, 0.5 * m * _G_MPS2 * a_f / big_l
    k_tr = 0.5 * m * p.cog_height_m / big_l
    i_f, i_r = p.wheel_inertia_kgm2, p.wheel_inertia_kgm2 + p.driveline_inertia_kgm2
    tyre_b = math.tan(0.5 * math.pi / p.tyre_shape)  # this magic-formula B peaks at sig = 1
    tyre_f = (
        h,
        r_w,
        1.0 / p.slip_peak,
        1.0 / p.slip_angle_front_rad,
        p.slip_min_speed_mps,
        p.mu,
        p.tyre_shape,
        tyre_b,
        p.front_side_grip,
    )
    tyre_r = (
        h,
        r_w,
        1.0 / p.slip_peak,
        1.0 / p.slip_angle_rear_rad,
        p.slip_min_speed_mps,
        p.mu,
        p.tyre_shape,
        tyre_b,
        1.0,
    )
    k_drag = 0.5 * p.air_density_kgpm3 * p.drag_area_m2
    v_kin, v_dyn = p.kinematic_below_mps, p.dynamic_above_mps
    inv_m, inv_iz = 1.0 / m, 1.0 / p.yaw_inertia_kgm2
    eff, redline = p.driveline_efficiency, p.redline_rpm
    fr0, fr1 = p.friction_nm, p.friction_nm_per_rpm

    for _ in range(n):
        delta += (delta_cmd - delta) * lag
        cd, sd = math.cos(delta), math.sin(delta)
        tr = k_tr * ax  # per-wheel load moved to the REAR axle (ax < 0 when braking)
        fz_f = max(0.0, fz_f0 - tr)
        fz_r = max(0.0, fz_r0 + tr)
        # Engine: clutch slips (engine held at clutch_rpm) until the wheels can carry it.
        rpm_w = 0.5 * (om_rl + om_rr) * rpm_per_radps
        if rpm_w < clutch_rpm:
            t_eng = accel * _engine_torque_nm(p, clutch_rpm)
        else:
            fric = fr0 + fr1 * rpm_w  # engine braking; throttle adds torque on top of it
            t_full = 0.0 if rpm_w >= redline else _engine_torque_nm(p, rpm_w) + fric
            t_eng = accel * t_full - fric
        t_axle = t_eng * ratio * (eff if t_eng > 0.0 else 1.0)
        du = h * ax
        vyf, vyr, dv = vy + a_f * yr, vy - b_r * yr, yr * ht
        wf = vyf * cd - vx * sd
        om_fl, fx_fl, fy_fl = _wheel(
            om_fl, (vx - dv) * cd + vyf * sd, du, wf, fz_f, 0.0, tb_f + crr_r * fz_f, i_f, tyre_f
        )
        om_fr, fx_fr, fy_fr = _wheel(
            om_fr, (vx + dv) * cd + vyf * sd, du, wf, fz_f, 0.0, tb_f + crr_r * fz_f, i_f, tyre_f
        )
        om_rl, fx_rl, fy_rl = _wheel(
            om_rl, vx - dv, du, vyr, fz_r, 0.5 * t_axle, tb_r + crr_r * fz_r, i_r, tyre_r
        )
        om_rr, fx_rr, fy_rr = _wheel(
            om_rr, vx + dv, du, vyr, fz_r, 0.5 * t_axle, tb_r + crr_r * fz_r, i_r, tyre_r
        )
        fxf, fyf = fx_fl + fx_fr, fy_fl + fy_fr
        fx_b = fxf * cd - fyf * sd + fx_rl + fx_rr
        fyf_b = fxf * sd + fyf * cd
        fyr = fy_rl + fy_rr
        ax = (fx_b - k_drag * vx * abs(vx)) * inv_m
        mz = a_f * fyf_b - b_r * fyr + ht * ((fx_fr - fx_fl) * cd + fx_rr - fx_rl)
        vx, vy, yr = (
            vx + h * (ax + vy * yr),
            vy + h * ((fyf_b + fyr) * inv_m - vx * yr),
            yr + h * mz * inv_iz,
        )
        wdyn = (abs(vx) - v_kin) / (v_dyn - v_kin)
        if wdyn < 1.0:  # blend toward the kinematic bicycle (rear axle does not slip)
            wdyn = max(0.0, wdyn)
            yr_kin = vx * math.tan(delta) / big_l
            yr = wdyn * yr + (1.0 - wdyn) * yr_kin
            vy = wdyn * vy + (1.0 - wdyn) * yr_kin * b_r
        psi += h * yr
        c, sn = math.cos(psi), math.sin(psi)
        x += h * (vx * c - vy * sn)
        y += h * (vx * sn + vy * c)

    rpm = max(p.idle_rpm, clutch_rpm, 0.5 * (om_rl + om_rr) * rpm_per_radps)
    psi = _wrap(psi)
    return CarState(
        x - off * math.cos(psi),
        y - off * math.sin(psi),
        psi,
        vx,
        vy,
        yr,
        om_fl,
        om_fr,
        om_rl,
        om_rr,
        gear,
        rpm,
        delta,
        ax,
        since,
        r_w,
    )
