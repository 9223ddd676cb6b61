"""Shared paths of the Python tests (run by ctest: python_tests)."""

import os
import sys

SOURCE_DIR = os.environ.get("HAMMER_SOURCE_DIR",
                            os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
RECORDING = os.path.join(SOURCE_DIR, "examples", "data", "macarena_synthetic.csv")  # synthetic
sys.path.insert(0, os.path.join(SOURCE_DIR, "python", "examples"))
