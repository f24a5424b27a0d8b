"""What every notebook starts with."""

SETUP = '''%matplotlib inline
import os
from pathlib import Path

import numpy as np
import matplotlib.pyplot as plt

import lagrangian_zoo as lz

# every file this notebook writes goes here (the tests point it at a temporary folder)
OUT = Path(os.environ.get("ZOO_NOTEBOOK_OUT", "notebook_out"))
OUT.mkdir(parents=True, exist_ok=True)'''
