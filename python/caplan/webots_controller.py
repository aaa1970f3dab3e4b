"""The e-puck controller that ``caplan export-webots`` writes beside its world.

Webots runs this file as the e-puck's controller. The robot is a Supervisor, so that it
can locate itself as the paper's overhead camera did. The controller reads its map and
options from the JSON file beside it (``caplan_epuck.json``). It then drives with
caplan's navigator (:func:`caplan.simulate.navigator`): the same odometry, controller
and replanning as ``caplan simulate``, fed with the e-puck's wheel encoders ("left wheel
sensor", "right wheel sensor") and driving its motors ("left wheel motor", "right wheel
motor"). Every N moves it locates itself and plans again from its cell with caplan.
caplan must be installed in the Python that Webots runs controllers with.

Frames: the world's arena is centred on the origin with z up (Webots' ENU), the map's
x along the world's +x and the map's y (rows, downwards in the map image) along the
world's -y (:func:`caplan.webots.map_pose`, :func:`caplan.webots.world_pose`).

At the end it writes ``caplan_result.json`` beside itself (travel time, moves, rotations,
plans, the final pose) and, when run by Webots, prints it as one line to the console.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

#: The configuration file beside the controller.
CONFIG_NAME = "caplan_epuck.json"
#: The result file it writes.
RESULT_NAME = "caplan_result.json"


def main(config_path: str | Path | None = None) -> dict[str, Any]:
    """Drive the e-puck from the start to the goal of the configuration; return the
    result (also written to ``caplan_result.json`` beside the configuration)."""
    import numpy as np
    from controller import Supervisor  # Webots' controller module

    from caplan.api import PlanOptions
    from caplan.simulate import Controller, Robot, navigator
    from caplan.webots import map_pose

    path = Path(config_path) if config_path is not None else Path(__file__).with_name(CONFIG_NAME)
    config = json.loads(path.read_text())
    grid = np.array([[int(cell) for cell in row] for row in config["grid"]], dtype=np.uint8)
    arena = tuple(config["arena"])
    robot_config = Robot(**config["robot"])
    controller_config = Controller(**config["controller"])

    robot = Supervisor()
    step = round(controller_config.control_period * 1000)
    motors = [robot.getDevice(name) for name in ("left wheel motor", "right wheel motor")]
    for motor in motors:
        motor.setPosition(float("inf"))
        motor.setVelocity(0.0)
    sensors = [robot.getDevice(name) for name in ("left wheel sensor", "right wheel sensor")]
    for sensor in sensors:
        sensor.enable(step)
    body = robot.getSelf()

    def located() -> tuple[float, float, float]:
        """The robot's pose in the map frame, from the supervisor (the camera)."""
        x, y, _ = body.getPosition()
        orientation = body.getOrientation()
        yaw = math.atan2(orientation[3], orientation[0])
        return map_pose(x, y, yaw, arena)

    nav = navigator(
        grid,
        tuple(config["start"]),
        tuple(config["goal"]),
        options=PlanOptions(**config["options"]),
        cell_size=config["cell_size"],
        robot=robot_config,
        controller=controller_config,
    )
    top = robot_config.max_wheel_speed
    # Sensors read from the first step on.
    running = robot.step(step) != -1
    start_time = robot.getTime()
    nav.locate(*located())
    while running:
        nav.encoders(*(sensor.getValue() for sensor in sensors))
        action = nav.next_action()
        while action == "fix":
            nav.fix(*located(), robot.getTime() - start_time)
            action = nav.next_action()
        if action == "done":
            break
        for motor, speed in zip(motors, nav.wheels, strict=True):
            motor.setVelocity(min(top, max(-top, speed)))
        running = robot.step(step) != -1
    for motor in motors:
        motor.setVelocity(0.0)
    final = located()
    goal_centre = [(c + 0.5) * config["cell_size"] for c in config["goal"]]
    result = {
        "finish": nav.finish or "stopped by Webots",
        "travel_time": robot.getTime() - start_time,
        "moves": nav.moves,
        "rotations": nav.rotations,
        "plans": nav.plans,
        "final_pose": list(final),
        "final_error": math.hypot(final[0] - goal_centre[0], final[1] - goal_centre[1]),
        "route": nav.route.tolist(),
    }
    path.with_name(RESULT_NAME).write_text(json.dumps(result, indent=1))
    return result


if __name__ == "__main__":  # pragma: no cover - run by Webots
    print(json.dumps(main()))
