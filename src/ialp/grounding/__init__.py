"""Perception that computes grounding predicates from the robot's own frames: a voxel map,
recognition behind an interface, open-vocabulary lookup, an occupancy grid and A*."""

from ialp.grounding.lookup import Lookup, Match
from ialp.grounding.mapping import MapPerception, Verdict
from ialp.grounding.occupancy import GoalPose, Occupancy, PlannedPath
from ialp.grounding.recognition import Detection, Recognizer, SimLabelRecognizer
from ialp.grounding.voxels import Instance, VoxelMap

__all__ = [
    "Detection",
    "GoalPose",
    "Instance",
    "Lookup",
    "MapPerception",
    "Match",
    "Occupancy",
    "PlannedPath",
    "Recognizer",
    "SimLabelRecognizer",
    "Verdict",
    "VoxelMap",
]
