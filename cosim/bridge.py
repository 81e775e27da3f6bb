"""The only module that talks to SUMO: start it, insert the cars, push the Host, read the scene.

It also chooses the binding. `binding="libsumo"` (the default) runs SUMO in this process, the
fast way, one simulation per process. TraCI talks to a SUMO process instead: `gui=True` starts
sumo-gui (libsumo's GUI is experimental), where the Host is highlighted and the view follows
it; `binding="traci"` starts a headless sumo; `binding="auto"` (the Gymnasium environment's)
takes libsumo unless another session holds it in this process. Every binding takes the same
calls and returns the same doubles, so a run gives the same results on each.

Conversions between SUMO and cosim live here and nowhere else:
- SUMO reports and takes a vehicle's FRONT BUMPER centre; cosim uses the body centre.
- SUMO's angle is in degrees clockwise from north; cosim's yaw is radians counter-clockwise
  from +x: yaw_rad = radians(90 - angle_deg).
- SUMO's lane position is the front bumper's distance along the lane (in the lane's nominal
  length); the Road maps (lane, position, lateral offset) to (s, d).

SUMO is started with the options the measured facts call for: collisions are detected and only
warned about (`warn`, never `teleport`), the minimum gap does not count as contact
(mingap-factor 0), nobody teleports (time-to-teleport -1), and the sublane model is on so that
lateral wandering (lcSigma) and lateral gaps to a Host that straddles a lane are modelled.

The Host is placed by moveToXY, which SUMO applies in two parts: during the step it first moves
the Host along its current lane by the route distance to the new position (what the collision
check and the "implied speed" sanity check see), then puts it on the lane it mapped the
position onto. Keeping that first part right is what keeps SUMO's Host where the Host is:
- its route runs once ahead (never the repeated loop the Agents get): a position behind the
  current one then has no route distance and the Host is not moved, where on a repeated route
  SUMO measured it to the next lap (warnings of a lap-length jump);
- lanes of one edge share a nominal length but not a geometric one, so where an edge mixes a
  straight and a bend one place has lane positions up to 8.7 m apart on neighbouring lanes
  (sumo_nets/test, e2): moving the Host across lanes by the difference of its positions on two
  lanes is a jump of that much. In such a step the bridge puts the Host on the lane SUMO would
  map it onto, at its new place there, instead of moving it by moveToXY (`_align_host_lane`);
  so too where its front is on the border of two lanes (within LANE_TIE_M), where SUMO's
  choice of lane can differ from ours;
- a front point beyond the end of its lane and before the start of the next (outside the
  corner their polylines make) is on no lane for moveToXY: it is moved on into the next lane
  by that gap, a few cm (`_across_lane_end`);
- a lane that ends without a connection (a lane drop, an acceleration lane) cannot carry the
  Host past its end: SUMO stops it there ("emergency stop ... no connection to the next edge").
  Near such an end the Host is moved onto the nearest lane that goes on.
"""

from __future__ import annotations

import contextlib
import io
import math
import shutil
import subprocess
import tempfile
from dataclasses import dataclass
from math import cos, radians, remainder, sin
from pathlib import Path
from typing import Literal

import libsumo
import numpy as np

from cosim.road.lane_shape import LaneShape, lane_shape
from cosim.road.road import Road
from cosim.sim.damage import ContactTracker
from cosim.sim.state import Snapshot, VehicleState, vehicle_state
from cosim.sim.traffic import AgentPlacement, vehicle_size, vtypes_xml

HOST_ID = "host"
TAU = math.tau
# m, moveToXY's search radius for the lane to map the Host onto. SUMO's default of 100 m makes
# it look at every lane in that radius (measured: 140-165 µs a call); a Host on the road is
# within ~2 m of a lane centreline, and 5 m costs 75-105 µs on nets with 1 m chords. SUMO
# walks the whole shape of each lane in range, so the cost goes with their points: ~35 µs on
# the shipped nets' 2.6-4.9 m chords (sumo_nets/README.md). Beyond the radius, keepRoute=2
# places the car off the network, where the run ends anyway (it left the road).
MOVE_MATCH_RADIUS_M = 5.0
# m; the Host's front turns away sideways by less than this in one step (at 20 m/s, 8 deg more
# heading than in the last step is 0.09 m): this much closer to its lane's side than its last
# step's sideways move predicts, the lane it maps onto is checked.
LANE_SWITCH_MARGIN_M = 0.3
# m; where the Host's front is this close to as near one lane as its neighbour (by our shapes),
# the bridge places it itself: SUMO's own choice there can differ from ours, and a Host mapped
# onto the other lane is moved by the difference of its positions on the two (3.4 m measured,
# test_4lane); adjacent lanes' polylines put their common border up to ~3 cm apart in bends
LANE_TIE_M = 0.1
# m a front point beyond a lane's end but before the next lane's start (the gap outside a
# polyline's corner) is moved on into the next lane: moveToXY maps such a point onto no lane
# (off the network for a step, measured at a junction of external/highway_loop)
CORNER_NUDGE_M = 0.005
CORNER_GAP_MAX_M = 0.5  # m; a larger gap is not a corner's (the Host is off the road)


class SimulationError(RuntimeError):
    """SUMO refused or failed; str() is SUMO's one-line reason."""


# What libsumo raises when SUMO refuses a command, or dies (a closed connection is fatal).
SUMO_ERRORS = (libsumo.TraCIException, libsumo.FatalTraCIError)
SUMO_VERSION = str(getattr(libsumo, "__version__", "unknown"))  # the libsumo that runs SUMO
TRACI_RETRIES = 600  # x 0.05 s: how long SUMO may take to load the network and listen
GUI_VIEW = "View #0"  # sumo-gui's first (only) view
GUI_ZOOM = 3000.0  # %, about 100 m across the view around the Host
GUI_HIGHLIGHT = (255, 0, 180, 255)  # RGBA of the circle drawn around the Host
_libsumo_in_use: list[Bridge] = []  # the session holding this process's libsumo, if any
VEHICLE_GETTERS = (
    "getLaneID", "getPosition", "getAngle", "getLanePosition", "getLateralLanePosition",
    "getSpeed", "getIDList",
)  # fmt: skip


def yaw_from_sumo_angle(angle_deg: float) -> float:
    """SUMO angle (deg, clockwise from north) -> yaw (rad, counter-clockwise from +x)."""
    return math.remainder(math.radians(90.0 - angle_deg), math.tau)


def sumo_angle_from_yaw(yaw_rad: float) -> float:
    """yaw (rad, counter-clockwise from +x) -> SUMO angle (deg, clockwise from north, [0, 360))."""
    return (90.0 - math.degrees(yaw_rad)) % 360.0


def centre_from_front(x: float, y: float, yaw: float, length: float) -> tuple[float, float]:
    """Body centre of a car whose front bumper centre is (x, y)."""
    return x - 0.5 * length * math.cos(yaw), y - 0.5 * length * math.sin(yaw)


def front_from_centre(x: float, y: float, yaw: float, length: float) -> tuple[float, float]:
    """Front bumper centre of a car whose body centre is (x, y)."""
    return x + 0.5 * length * math.cos(yaw), y + 0.5 * length * math.sin(yaw)


@dataclass(frozen=True)
class HostPose:
    """What the Host's own dynamics say, pushed to SUMO each step (centre frame)."""

    x_m: float
    y_m: float
    yaw_rad: float
    speed_mps: float


@dataclass(frozen=True)
class HostSpec:
    length_m: float
    width_m: float
    s_m: float  # start, centre along the road
    lane_index: int
    max_decel_mps2: float = 9.81  # the hardest the Host's car can brake (tyre friction mu * g)


class Bridge:
    """A SUMO session (context manager). `start()` inserts everyone; `step()` advances it."""

    def __init__(
        self,
        net_path: str | Path,
        road: Road,
        *,
        step_s: float,
        seed: int,
        agents: list[AgentPlacement],
        profiles: dict[str, dict[str, str]],
        host: HostSpec | None,
        horizon_s: float,
        lateral_resolution_m: float = 0.8,
        log_path: str | Path | None = None,
        binding: Literal["libsumo", "traci", "auto"] = "libsumo",
        gui: bool = False,
        gui_delay_ms: float = 0.0,
    ) -> None:
        self.net_path = Path(net_path)
        self.road = road
        self.step_s = step_s
        self.seed = seed
        self.agents = agents
        self.profiles = profiles
        self.host = host
        self.horizon_s = horizon_s
        self.lateral_resolution_m = lateral_resolution_m
        self.log_path = log_path
        self.binding = binding
        self.gui = gui
        self.gui_delay_ms = gui_delay_ms
        self._sumo = libsumo  # the binding: libsumo, or a TraCI connection to sumo-gui
        self._get: tuple = ()  # its per-car getters (_vehicle_getters)
        self._errors: tuple[type[BaseException], ...] = SUMO_ERRORS
        # a refused command (not a dead SUMO): libsumo's, and TraCI's once it is the binding
        self._refused: tuple[type[BaseException], ...] = (libsumo.TraCIException,)
        self._tmp: Path | None = None
        self._open = False
        self._sizes: dict[str, tuple[float, float]] = {}
        self._tracker = ContactTracker(step_s)
        self._step = 0
        self._host_s = host.s_m if host else 0.0
        self._host_pose: HostPose | None = None
        self._respawn: dict[str, AgentPlacement] = {}
        self._lanes: dict[str, tuple[str, int, object]] = {}
        # The Host as SUMO has it after the last step: lane, lane position (front), lateral.
        self._host_lane = ""
        self._host_lane_pos = 0.0
        self._host_lateral = 0.0
        self._host_lateral_step = 0.0  # its change in the last step, on the same lane
        self._host_front: tuple[float, float] | None = None  # the front bumper last pushed
        self._host_route_edge = ""  # the first edge of the route the Host was last given
        self._shapes: dict[str, LaneShape] = {}
        self._host_here: LaneShape | None = None  # the shape of _host_lane

    # ------------------------------------------------------------------ lifecycle
    def __enter__(self) -> Bridge:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def close(self) -> None:
        if self._open:
            self._open = False
            # A fatal SUMO error may have closed it already: nothing left to release then.
            with contextlib.suppress(Exception):
                self._sumo.close()
            if self in _libsumo_in_use:
                _libsumo_in_use.remove(self)
        if self._tmp is not None:
            shutil.rmtree(self._tmp, ignore_errors=True)
            self._tmp = None

    def start(self, host_pose: HostPose | None = None) -> Snapshot:
        """Start SUMO, insert every car, and return the first Snapshot (t = one step)."""
        self._tmp = Path(tempfile.mkdtemp(prefix="cosim-"))
        vtypes = self._tmp / "vtypes.add.xml"
        host_attrs = {}
        if self.host is not None:
            host_attrs = {
                "length": f"{self.host.length_m}",
                "width": f"{self.host.width_m}",
                "maxSpeed": "60",  # the Host's own dynamics bound its speed, not SUMO
                # SUMO warns of "emergency braking" above this; the car model brakes up to its
                # tyres' mu * g and a little more (10.5 m/s^2 measured at mu = 1): its real
                # braking is not an emergency. Followers read `decel` (kept), not this.
                "emergencyDecel": f"{1.5 * self.host.max_decel_mps2:.3f}",
                "color": "1,1,1",
            }
        vtypes.write_text(vtypes_xml(self.profiles, host_attrs))
        args = [
            "sumo", "-n", str(self.net_path), "--additional-files", str(vtypes),
            "--step-length", f"{self.step_s:.9g}", "--seed", str(self.seed),
            "--collision.action", "warn", "--collision.mingap-factor", "0",
            "--collision.check-junctions", "true", "--time-to-teleport", "-1",
            "--no-step-log", "true", "--no-warnings", "true",
            "--error-log", str(self.log_path or self._tmp / "sumo.log"),
        ]  # fmt: skip
        if self.lateral_resolution_m > 0:
            args += ["--lateral-resolution", f"{self.lateral_resolution_m:g}"]
        self._connect(args)
        self._get = _vehicle_getters(self._sumo)
        self._open = True
        sumo_dt = self._sumo.simulation.getDeltaT()  # s; SUMO's clock counts whole ms
        if abs(sumo_dt - self.step_s) > 1e-9:
            self.close()
            raise SimulationError(
                f"SUMO steps {sumo_dt:g} s where the step is {self.step_s:g} s: a step must be "
                "a whole number of milliseconds"
            )
        try:
            self._insert(host_pose)
            snap = self.step(host_pose)
            if self.gui and self.host is not None:
                self._sumo.vehicle.highlight(HOST_ID, GUI_HIGHLIGHT)
                self._sumo.gui.trackVehicle(GUI_VIEW, HOST_ID)
                self._sumo.gui.setZoom(GUI_VIEW, GUI_ZOOM)
            return snap
        except self._errors as error:
            raise SimulationError(_reason(error)) from None

    def _connect(self, args: list[str]) -> None:
        """Start SUMO with `args`: in this process (libsumo), or a sumo / sumo-gui process
        (TraCI)."""
        traci_wanted = self.gui or self.binding == "traci"
        if not traci_wanted and not (self.binding == "auto" and _libsumo_in_use):
            if _libsumo_in_use:
                raise SimulationError(
                    "libsumo runs one simulation per process and another one is open here: "
                    "close it first, or run each in its own process"
                )
            try:
                libsumo.start(args)
            except Exception as error:
                raise SimulationError(f"SUMO did not start: {_reason(error)}") from None
            _libsumo_in_use.append(self)
            return
        import sumolib  # TraCI: only for a GUI run or a second session in this process
        import traci

        self._errors = (*SUMO_ERRORS, traci.TraCIException, traci.FatalTraCIError)
        self._refused = (libsumo.TraCIException, traci.TraCIException)
        program = "sumo-gui" if self.gui else "sumo"
        args = [sumolib.checkBinary(program), *args[1:]]
        if self.gui:
            args += ["--start", "--quit-on-end", "--delay", f"{self.gui_delay_ms:g}"]
        port = sumolib.miscutils.getFreeSocketPort()
        process = subprocess.Popen([*args, "--remote-port", str(port)], stdout=subprocess.DEVNULL)
        try:
            # TraCI prints each retry while SUMO loads the network: not the run's output.
            with contextlib.redirect_stdout(io.StringIO()):
                self._sumo = traci.connect(
                    port, numRetries=TRACI_RETRIES, proc=process, waitBetweenRetries=0.05
                )
        except Exception as error:
            process.kill()
            process.wait()
            raise SimulationError(f"{program} did not start: {_reason(error)}") from None

    def _route_from(self, edge: str) -> str:
        """A route id that starts at `edge` and runs for the whole horizon (loops repeated)."""
        route_id = f"from_{edge}"
        if route_id in self._routes:
            return route_id
        edges = list(self.road.edges)
        k = edges.index(edge)
        if self.road.closed:
            laps = int(math.ceil(self.horizon_s * 40.0 / self.road.length_m)) + 2  # 40 m/s bound
            seq = edges[k:] + edges[:k]
            self._sumo.route.add(route_id, seq * laps)
        else:
            self._sumo.route.add(route_id, edges[k:])
        self._routes.add(route_id)
        return route_id

    def _host_route(self, edge: str) -> str:
        """A route id for the Host from `edge` on, each edge once: on a loop every edge but the
        one before `edge` (a position mapped back onto it must have no route distance)."""
        route_id = f"host_from_{edge}"
        if route_id not in self._routes:
            edges = list(self.road.edges)
            k = edges.index(edge)
            seq = (edges[k:] + edges[:k])[:-1] if self.road.closed else edges[k:]
            self._sumo.route.add(route_id, seq or [edge])
            self._routes.add(route_id)
        return route_id

    def _insert(self, host_pose: HostPose | None) -> None:
        self._routes: set[str] = set()
        for agent in self.agents:
            self._add_agent(agent)
        if self.host is not None:
            length = self.host.length_m
            edge, pos = self.road.sumo_position(self.host.s_m + length / 2)
            self._sumo.vehicle.add(
                HOST_ID, self._host_route(edge), typeID="host", departPos=f"{pos:.3f}",
                departLane=str(self.host.lane_index), departSpeed="0",
            )  # fmt: skip
            self._host_route_edge = edge
            self._sumo.vehicle.setSpeedMode(HOST_ID, 0)  # SUMO must not brake or cap the Host
            self._sumo.vehicle.setLaneChangeMode(HOST_ID, 0)
            self._sizes[HOST_ID] = (self.host.length_m, self.host.width_m)

    def _add_agent(self, agent: AgentPlacement) -> None:
        length, width = vehicle_size(self.profiles[agent.profile])
        edge, pos = self.road.sumo_position(agent.s_m + length / 2)
        # the lanes of the edge its front departs on (the Road's at its centre may be more)
        lanes = self._sumo.edge.getLaneNumber(edge)
        self._sumo.vehicle.add(
            agent.id, self._route_from(edge), typeID=agent.profile, departPos=f"{pos:.3f}",
            departLane=str(min(agent.lane_index, lanes - 1)), departSpeed="desired",
        )  # fmt: skip
        self._sizes[agent.id] = (length, width)
        self._respawn[agent.id] = agent

    # ------------------------------------------------------------------ stepping
    def step(self, host_pose: HostPose | None) -> Snapshot:
        """Push the Host's pose, advance SUMO one step and read the scene."""
        sumo = self._sumo
        try:
            if host_pose is not None and self.host is not None:
                self._push_host(host_pose)
            sumo.simulationStep()
            self._step += 1
            collisions = [(c.collider, c.victim) for c in sumo.simulation.getCollisions()]
            if not self.road.closed:
                self._reinsert_arrived()
            return self._snapshot(collisions)
        except self._errors as error:
            raise SimulationError(_reason(error)) from None

    def _push_host(self, host_pose: HostPose) -> None:
        """The Host's pose and speed to SUMO, for the coming step."""
        vehicle = self._sumo.vehicle
        fx, fy = front_from_centre(
            host_pose.x_m, host_pose.y_m, host_pose.yaw_rad, self.host.length_m
        )
        vehicle.setSpeed(HOST_ID, host_pose.speed_mps)  # what followers react to
        angle = sumo_angle_from_yaw(host_pose.yaw_rad)
        if not self._align_host_lane(fx, fy, host_pose.speed_mps):
            mx, my = self._across_lane_end(fx, fy, host_pose.speed_mps)
            vehicle.moveToXY(HOST_ID, "", -1, mx, my, angle, 2, MOVE_MATCH_RADIUS_M)
        self._host_front = (fx, fy)
        self._host_pose = host_pose

    def _shape(self, lane_id: str) -> LaneShape:
        shape = self._shapes.get(lane_id)
        if shape is None:
            lane = self._sumo.lane
            # a link is (lane, ..., via, ...): the via lane (a junction's internal lane) first
            ahead = tuple(link[4] or link[0] for link in lane.getLinks(lane_id))
            shape = self._shapes[lane_id] = lane_shape(
                np.array(lane.getShape(lane_id), dtype=float),
                lane.getLength(lane_id),
                lane.getWidth(lane_id),
                ahead,
            )
        return shape

    def _across_lane_end(self, fx: float, fy: float, speed_mps: float) -> tuple[float, float]:
        """The front point to give moveToXY: (fx, fy), or, where it lies in the gap outside the
        corner between the Host's lane and the next (beyond the one's end, before the other's
        start), that point moved on into the next lane by the gap (a few cm)."""
        here = self._host_here
        if here is None or not here.next_lanes:
            return fx, fy
        if self._host_lane_pos + 2.0 * speed_mps * self.step_s < here.length_m:
            return fx, fy  # the end is not within reach this step
        if here.past_end_m(fx, fy) <= 0.0:
            return fx, fy
        ahead = min(
            (self._shape(ln) for ln in here.next_lanes), key=lambda s: abs(s.before_start_m(fx, fy))
        )
        gap = ahead.before_start_m(fx, fy)
        if not 0.0 < gap < CORNER_GAP_MAX_M:
            return fx, fy
        ux, uy = ahead.start_direction()
        return fx + (gap + CORNER_NUDGE_M) * ux, fy + (gap + CORNER_NUDGE_M) * uy

    def _align_host_lane(self, fx: float, fy: float, speed_mps: float) -> bool:
        """Before the step: if the Host's new front (fx, fy) lies nearer another lane of the
        edge SUMO has it on (a junction's internal edge too: lanes that part or join there
        differ in length), or its lane ends within reach without a connection, put it on that
        lane (the nearest that goes on, near such an end) at the new front's place there, and
        return True: that step has no moveToXY, which would count the lateral move from the
        new lane's centre as driven (a 2.5 m "jump" at a lane change in a bend, measured).
        A front on the border of its lane and the neighbour's (LANE_TIE_M) is placed so too,
        on the nearer of the two."""
        here, previous = self._host_here, self._host_front
        if here is None or previous is None:
            return False  # not on a lane yet, or off the network
        # where the front will be across its lane, from how it moved in the last step (a lane
        # of a junction can run at an angle to the road: 0.4 m a step measured)
        across = abs(self._host_lateral) + abs(self._host_lateral_step)
        near_side = across > 0.5 * here.width_m - LANE_SWITCH_MARGIN_M
        reach = self._host_lane_pos + 2.0 * speed_mps * self.step_s + self.host.length_m
        near_dead_end = not here.goes_on and reach > here.length_m
        if not (near_side or near_dead_end):
            return False
        lane_id = self._host_lane
        edge, _, index = lane_id.rpartition("_")
        lanes = [f"{edge}_{k}" for k in range(self._sumo.edge.getLaneNumber(edge))]
        if near_dead_end:
            lanes = [ln for ln in lanes if self._shape(ln).goes_on] or lanes
        else:  # it can only have come nearer the neighbour on the side it is at
            k = int(index)
            heading = self._host_lateral + self._host_lateral_step
            side = k + (1 if heading > 0 else -1)  # lateral + left: the higher index
            lanes = [lane_id] + ([lanes[side]] if 0 <= side < len(lanes) else [])
        near = self._host_lane_pos
        located = {ln: self._shape(ln).locate(fx, fy, near) for ln in lanes}
        target = min(lanes, key=lambda ln: located[ln][0])
        # on the border between the two (within LANE_TIE_M), placed here even on its own lane
        tie = len(lanes) == 2 and abs(located[lanes[0]][0] - located[lanes[1]][0]) < LANE_TIE_M
        if target == lane_id and not (tie and not near_dead_end):
            return False
        _, pos, lateral = located[target]
        try:
            # SUMO moves the Host on by its speed in the step after a moveTo (not after a
            # moveToXY): placed that much short, it ends the step where its front is
            self._sumo.vehicle.moveTo(HOST_ID, target, max(pos - speed_mps * self.step_s, 0.0))
        except self._refused:
            return False  # a junction lane whose way on is not on the Host's route: SUMO maps it
        self._sumo.vehicle.setLateralLanePosition(HOST_ID, lateral)
        return True

    def _reinsert_arrived(self) -> None:
        """On an open route, Agents that reached its end start again upstream."""
        for vid in self._sumo.simulation.getArrivedIDList():
            if vid == HOST_ID or vid not in self._respawn:
                continue
            first = self.road.edges[0]
            self._sumo.vehicle.add(
                vid, self._route_from(first), typeID=self._respawn[vid].profile,
                departPos="base", departLane="best", departSpeed="desired",
            )  # fmt: skip

    def _lane_info(self, lane_id: str) -> tuple[str, int, object]:
        """(edge id, lane index, Road placement or None) of a SUMO lane id, cached."""
        info = self._lanes.get(lane_id)
        if info is None:
            edge, _, index = lane_id.rpartition("_")
            ref = self.road.lanes.get(lane_id) if self.road.lanes else None
            info = self._lanes[lane_id] = (edge, int(index) if index.isdigit() else -1, ref)
        return info

    def _snapshot(self, collisions: list[tuple[str, str]]) -> Snapshot:
        lane_id_of, position_of, angle_of, lane_pos_of, lateral_of, speed_of, ids = self._get
        sizes, lanes = self._sizes, self._lanes
        agents: list[VehicleState] = []
        host: VehicleState | None = None
        for vid in ids():
            length, width = sizes[vid]
            lane_id = lane_id_of(vid)
            edge, lane_index, ref = lanes.get(lane_id) or self._lane_info(lane_id)
            if vid == HOST_ID and self._host_pose is not None:
                host = self._host_state(lane_id, edge, lane_index, length, width)
                continue
            fx, fy = position_of(vid)
            # yaw_from_sumo_angle and centre_from_front, written out: 21 cars a step
            yaw = remainder(radians(90.0 - angle_of(vid)), TAU)
            half = 0.5 * length
            x, y = fx - half * cos(yaw), fy - half * sin(yaw)
            if ref is None:  # a lane off the route: the getters would be wasted
                s = d = math.nan
            else:  # Road.sumo_to_sd; SUMO's lane position is the front bumper's
                s, d = ref.to_sd(lane_pos_of(vid) - half, lateral_of(vid))
            state = vehicle_state(
                vid, x, y, yaw, speed_of(vid), length, width, edge, lane_index, s, d
            )
            if vid == HOST_ID:
                host = state
            else:
                agents.append(state)
        cars = agents if host is None else [host, *agents]
        t_s = self._step * self.step_s
        contacts = self._tracker.update(t_s, cars, collisions) if len(cars) > 1 else []
        return Snapshot(t_s, self._step, host, tuple(agents), tuple(contacts))

    def _host_state(
        self, lane_id: str, edge: str, lane_index: int, length: float, width: float
    ) -> VehicleState:
        """The Host as its own dynamics have it (the pose pushed), on the lane SUMO has it on;
        what the next step's lane check needs is kept."""
        vehicle, road = self._sumo.vehicle, self.road
        lateral = vehicle.getLateralLanePosition(HOST_ID)
        same = lane_id == self._host_lane
        self._host_lateral_step = lateral - self._host_lateral if same else 0.0
        if not same:
            self._host_here = self._shape(lane_id) if lane_id else None
        self._host_lane, self._host_lateral = lane_id, lateral
        self._host_lane_pos = vehicle.getLanePosition(HOST_ID)
        if lane_index >= 0 and edge != self._host_route_edge and edge in road.edges:
            # onto the next edge: the route again runs once ahead from here
            vehicle.setRouteID(HOST_ID, self._host_route(edge))
            self._host_route_edge = edge
        pose = self._host_pose
        x, y, yaw, speed = pose.x_m, pose.y_m, pose.yaw_rad, pose.speed_mps
        s, d = road.project_one(x, y, self._host_s)
        self._host_s = s
        return vehicle_state(HOST_ID, x, y, yaw, speed, length, width, edge, lane_index, s, d)

    def bare_step(self, host_pose: HostPose | None = None) -> None:
        """One SUMO step and nothing read back: the floor the benchmarks compare with. With
        `host_pose`, the Host is pushed first as `step` pushes it (the floor of a step that
        moves the Host); the scene's Snapshot is not updated either way."""
        try:
            if host_pose is not None and self.host is not None:
                self._push_host(host_pose)
            self._sumo.simulationStep()
        except self._errors as error:
            raise SimulationError(_reason(error)) from None


def _vehicle_getters(sumo) -> tuple:
    """The snapshot's per-car getters of a binding, in _snapshot's order. For libsumo its C
    functions themselves: each of libsumo's Python methods only forwards to one, and the
    forwarding is ~20 % of a getter's cost (126 calls a step with 20 Agents)."""
    names = VEHICLE_GETTERS
    if sumo is libsumo:
        direct = [getattr(getattr(libsumo, "_libsumo", None), f"vehicle_{n}", None) for n in names]
        if all(direct):
            return tuple(direct)
    return tuple(getattr(sumo.vehicle, name) for name in names)


def _reason(error: BaseException) -> str:
    text = str(error).strip().splitlines()
    return text[0] if text else type(error).__name__
