"""A stand-in for Webots' ``controller`` module, for testing caplan's e-puck controller.

Just enough of ``Supervisor``, ``Motor``, ``PositionSensor`` and ``Node``: the e-puck's
differential drive integrated in Webots' world frame (ENU: x east, y north, yaw
counter-clockwise about z) by rotating the robot about its instantaneous centre of
curvature every basic time step, and position sensors that read the wheel angles at a
resolution of 2π/1000 rad, as the e-puck's do. No collisions: a test checks the trace
against the world's boxes itself.

Configure it with :func:`configure` before the controller creates its ``Supervisor``;
the poses it went through are in :data:`TRACE` as ``(time, x, y, yaw)``.
"""

from __future__ import annotations

import math

#: The state of the simulated world.
WORLD: dict[str, float] = {}
#: ``(time, x, y, yaw)`` after every basic time step.
TRACE: list[tuple[float, float, float, float]] = []


def configure(
    *,
    x: float,
    y: float,
    yaw: float,
    wheel_radius: float = 0.0205,
    axle: float = 0.052,
    resolution: float = 2 * math.pi / 1000,
    max_velocity: float = 6.28,
    basic_time_step: int = 16,
    max_time: float = 3600.0,
) -> None:
    """Place the robot and set its constants; clears :data:`TRACE`."""
    WORLD.clear()
    WORLD.update(
        x=x,
        y=y,
        yaw=yaw,
        wheel_radius=wheel_radius,
        axle=axle,
        resolution=resolution,
        max_velocity=max_velocity,
        basic_time_step=basic_time_step,
        max_time=max_time,
    )
    TRACE.clear()


class Motor:
    def __init__(self) -> None:
        self.velocity = 0.0
        self.position = 0.0

    def setPosition(self, position: float) -> None:
        if position != math.inf:
            raise ValueError("the stand-in only drives motors in velocity mode")
        self.position = position

    def setVelocity(self, velocity: float) -> None:
        if abs(velocity) > WORLD["max_velocity"] + 1e-12:
            raise ValueError(f"velocity {velocity} exceeds maxVelocity {WORLD['max_velocity']}")
        self.velocity = velocity

    def getMaxVelocity(self) -> float:
        return WORLD["max_velocity"]


class PositionSensor:
    def __init__(self) -> None:
        self.angle = 0.0
        self.period = 0

    def enable(self, period: int) -> None:
        self.period = period

    def getValue(self) -> float:
        if not self.period:
            return math.nan
        resolution = WORLD["resolution"]
        return round(self.angle / resolution) * resolution


class Node:
    def getPosition(self) -> list[float]:
        return [WORLD["x"], WORLD["y"], 0.0]

    def getOrientation(self) -> list[float]:
        cos, sin = math.cos(WORLD["yaw"]), math.sin(WORLD["yaw"])
        return [cos, -sin, 0.0, sin, cos, 0.0, 0.0, 0.0, 1.0]


class Robot:
    def __init__(self) -> None:
        if not WORLD:
            raise RuntimeError("configure() the stand-in world first")
        self.time = 0.0
        self.devices = {
            "left wheel motor": Motor(),
            "right wheel motor": Motor(),
            "left wheel sensor": PositionSensor(),
            "right wheel sensor": PositionSensor(),
        }

    def getBasicTimeStep(self) -> float:
        return WORLD["basic_time_step"]

    def getTime(self) -> float:
        return self.time

    def getDevice(self, name: str) -> Motor | PositionSensor:
        return self.devices[name]

    def step(self, period: int) -> int:
        basic = int(WORLD["basic_time_step"])
        if period % basic:
            raise ValueError(f"step {period} ms is not a multiple of {basic} ms")
        if self.time >= WORLD["max_time"]:
            return -1
        for _ in range(period // basic):
            self._integrate(basic / 1000)
        return 0

    def _integrate(self, dt: float) -> None:
        left = self.devices["left wheel motor"].velocity
        right = self.devices["right wheel motor"].velocity
        self.devices["left wheel sensor"].angle += left * dt
        self.devices["right wheel sensor"].angle += right * dt
        radius, axle = WORLD["wheel_radius"], WORLD["axle"]
        v_left, v_right = left * radius, right * radius
        x, y, yaw = WORLD["x"], WORLD["y"], WORLD["yaw"]
        omega = (v_right - v_left) / axle
        if abs(omega * dt) < 1e-6:
            # Nearly straight: the centre of curvature is too far away to rotate about
            # accurately; the mid-step heading is exact to O(dt · (ω dt)²).
            heading = yaw + omega * dt / 2
            x += (v_left + v_right) / 2 * dt * math.cos(heading)
            y += (v_left + v_right) / 2 * dt * math.sin(heading)
            yaw += omega * dt
        else:
            # Rotate about the instantaneous centre of curvature.
            turn_radius = axle / 2 * (v_right + v_left) / (v_right - v_left)
            centre_x = x - turn_radius * math.sin(yaw)
            centre_y = y + turn_radius * math.cos(yaw)
            angle = omega * dt
            cos, sin = math.cos(angle), math.sin(angle)
            x, y = (
                centre_x + cos * (x - centre_x) - sin * (y - centre_y),
                centre_y + sin * (x - centre_x) + cos * (y - centre_y),
            )
            yaw += angle
        WORLD.update(x=x, y=y, yaw=yaw)
        self.time += dt
        TRACE.append((self.time, x, y, yaw))


class Supervisor(Robot):
    def getSelf(self) -> Node:
        return Node()
