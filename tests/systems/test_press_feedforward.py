"""PressFeedforward alone, with FixValue/Eval: the torques of a downward force at the sponge face."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator

from icub_drake.robot.ik import sponge_ik
from icub_drake.station import sponge_face_frame
from icub_drake.systems.press_feedforward import PressFeedforward


def test_press_feedforward_is_the_jacobian_transpose_of_a_downward_force(station):
    plant, face, joints = station.plant, sponge_face_frame(station), station.robot.arm_joints
    context_plant = plant.CreateDefaultContext()
    q = sponge_ik(plant, context_plant, face, joints, np.array([-0.22, 0.12, -0.03]))
    system = PressFeedforward(plant, joints, face)
    context = system.CreateDefaultContext()
    system.GetInputPort("position_measured").FixValue(context, q)
    system.GetInputPort("press_force").FixValue(context, [5.0])
    Simulator(system, context).AdvanceTo(0.015)
    tau = system.GetOutputPort("torque_feedforward").Eval(context)
    # Virtual work: τ·δq equals the force's work on the face's displacement for any small δq.
    plant.SetPositions(context_plant, q)
    p0 = face.CalcPoseInWorld(context_plant).translation()
    dq = np.full(7, 1e-6)
    plant.SetPositions(context_plant, q + dq)
    dp = face.CalcPoseInWorld(context_plant).translation() - p0
    assert tau @ dq == pytest.approx(np.array([0, 0, -5.0]) @ dp, rel=1e-4)
    system.GetInputPort("press_force").FixValue(context, [0.0])
    Simulator(system, context).AdvanceTo(0.03)
    assert np.all(system.GetOutputPort("torque_feedforward").Eval(context) == 0.0)
