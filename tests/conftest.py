import pytest

import lagrangian_zoo as lz


@pytest.fixture(scope="session")
def rotary():
    return lz.load("rotary_pendulum")


@pytest.fixture(scope="session")
def torque_test(rotary):
    return lz.run_scenario(rotary, "paper_torque_test")
