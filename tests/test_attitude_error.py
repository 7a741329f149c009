"""The controller's attitudeError output against the exact angle, from 1e-12 rad to pi.

The measured quaternion is Lambda_target (x) (cos(theta/2), sin(theta/2) n): its angle
from the target is theta itself, up to the rounding of the inputs. With an exact target
(the identity, or a half-turn about a body axis, whose product only permutes and negates
components) that rounding is relative (~1e-16), so attitudeError must equal theta to a
relative 1e-9 at every angle; 2 acos(|dot|) read 0 below about 2e-8 rad. With a general
target the rounded product carries an absolute error of a few 1e-16 rad, which no
formula can undo: there the bound is 1e-9 theta + 1e-15 rad.
"""
import math

import numpy as np
import pytest

from fmu_fixtures import Instance, fmi2OK, vector

ANGLES = [*np.logspace(-12, 0, 25), 2.0, 3.0, math.pi - 1e-6, math.pi - 1e-9, math.pi]
AXES = [(1.0, 0.0, 0.0), (0.0, 0.0, -1.0), (1 / 3, 2 / 3, -2 / 3), (0.6, -0.8, 0.0)]
EXACT_TARGETS = [(1.0, 0.0, 0.0, 0.0), (0.0, 1.0, 0.0, 0.0), (0.0, 0.0, 0.0, -1.0)]


def hamilton(a, b):
    a0, av, b0, bv = a[0], np.asarray(a[1:]), b[0], np.asarray(b[1:])
    return np.array([a0 * b0 - av @ bv, *(a0 * bv + b0 * av + np.cross(av, bv))])


def rotation(theta, axis):
    return np.array([math.cos(theta / 2), *(math.sin(theta / 2) * np.asarray(axis))])


def attitude_errors(target, measured_quaternions):
    """attitudeError (rad) of the quaternion law with target `target` for each measured quaternion."""
    with Instance("AttitudeController") as fmu:
        parameters = {"law": 2} | dict(zip(vector("Lambda_target", 4), target))
        assert fmu.initialize(parameters) == fmi2OK, fmu.messages
        errors = []
        for measured in measured_quaternions:
            assert fmu.set_reals(vector("Lambda", 4), list(measured)) == fmi2OK, fmu.messages
            errors.append(fmu.get(["attitudeError"])[0])
        return np.array(errors)


@pytest.mark.parametrize("target", EXACT_TARGETS, ids=["identity", "half-turn-x", "half-turn-minus-z"])
def test_attitude_error_is_exact_from_1e_12_rad_to_pi(target):
    cases = [(theta, axis) for theta in ANGLES for axis in AXES]
    errors = attitude_errors(target, [hamilton(target, rotation(theta, axis)) for theta, axis in cases])
    expected = np.array([theta for theta, _ in cases])
    relative = np.abs(errors - expected) / expected
    assert relative.max() <= 1e-9, (cases[relative.argmax()], errors[relative.argmax()])


def test_attitude_error_takes_the_shorter_way_and_ignores_the_sign():
    """Past pi the angle is 2 pi - theta (theta itself rounded to 1e-15 rad); -Lambda is the same attitude."""
    thetas = [math.pi + 1e-9, 4.0, 2 * math.pi - 1e-6]
    measured = [rotation(theta, AXES[2]) for theta in thetas]
    errors = attitude_errors(EXACT_TARGETS[0], measured + [-q for q in measured])
    expected = np.array([2 * math.pi - theta for theta in thetas] * 2)
    assert (np.abs(errors - expected) <= 1e-9 * expected + 1e-15).all(), errors - expected


def test_attitude_error_with_a_general_target_is_limited_by_the_rounding_of_the_inputs():
    target = rotation(2.2, (2 / 7, 3 / 7, 6 / 7))
    cases = [(theta, axis) for theta in ANGLES for axis in AXES]
    errors = attitude_errors(target, [hamilton(target, rotation(theta, axis)) for theta, axis in cases])
    expected = np.array([theta for theta, _ in cases])
    assert (np.abs(errors - expected) <= 1e-9 * expected + 1e-15).all()
    assert errors.min() > 0  # never the 0 that acos gave below ~2e-8 rad
