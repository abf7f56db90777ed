"""Fixtures of the PDDL tests: the room domain, the five tasks and their scene."""

from __future__ import annotations

import pytest

from ialp.pddl import Domain, Semantics, State, TypedObject, room_domain, semantics_for
from ialp.tasks import Task, get_task, task_names

TASK_NAMES = ("insert_book", "lift_bucket", "place_box", "take_jacket", "take_pillbox")


@pytest.fixture(scope="session")
def room() -> Domain:
    return room_domain()


@pytest.fixture(scope="session")
def tasks() -> dict[str, Task]:
    assert tuple(sorted(task_names())) == TASK_NAMES
    return {n: get_task(n) for n in TASK_NAMES}


@pytest.fixture(scope="session")
def task(tasks: dict[str, Task]) -> Task:
    """The place_box task: its scene holds every object of the paper's room."""
    return tasks["place_box"]


@pytest.fixture(scope="session")
def objects(task: Task) -> tuple[TypedObject, ...]:
    return task.objects


@pytest.fixture(scope="session")
def sem(room: Domain, objects: tuple[TypedObject, ...]) -> Semantics:
    return semantics_for(room, tuple(sorted(objects)))


@pytest.fixture(scope="session")
def init(task: Task) -> State:
    return task.init
