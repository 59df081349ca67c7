"""The weld task as data: one frozen configuration tree (:mod:`.schema`), its checks
(:mod:`.validate`) and its loading with overrides (:mod:`.load`)."""
from weld_robot.scenario.load import (PAPER_LENGTH_TASK, PAPER_PROGRAM, PAPER_TASK, TABLE4_MEASUREMENTS, TASKS,
                                      load_scenario, scenario_for, with_overrides)
from weld_robot.scenario.schema import (COMPENSATION, CompensationConfig, FidelityConfig, MeasurementPose, Scenario,
                                        SimulationConfig, SteppingSettings, TableSettings)

__all__ = ["COMPENSATION", "CompensationConfig", "FidelityConfig", "MeasurementPose", "PAPER_LENGTH_TASK", "PAPER_PROGRAM",
           "PAPER_TASK", "Scenario", "SimulationConfig", "SteppingSettings", "TABLE4_MEASUREMENTS", "TASKS",
           "TableSettings", "load_scenario", "scenario_for", "with_overrides"]
