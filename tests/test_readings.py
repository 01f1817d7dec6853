"""The literal reading is one rule: the reading built, the predicate and the table mask agree."""

import pandas as pd
import pytest

from replication.claims.readings import (ANY, axis_values, baseline, downstream_plant_readings, is_literal,
                                         literal_mask, literal_plant_reading)
from replication.config import validate_config


@pytest.mark.parametrize("first", ["printed", "computed"])
def test_literal_plant_reading_is_the_one_is_literal_and_literal_mask_accept(first):
    rd = validate_config({"readings": {"plant_parameters": [first, "printed" if first == "computed" else "computed"],
                                       "damping": [0.02, 0.0]}})["readings"]
    lit = literal_plant_reading(rd)
    readings = downstream_plant_readings(rd)
    assert readings[0] == lit
    assert lit["damping"] == 0.02 and lit["plant_parameters"] == first
    assert all((lit[a] == ANY) == (first == "printed") for a in ("lambdas", "normalisation"))
    assert [is_literal(r, rd) for r in readings] == [r == lit for r in readings]
    df = pd.DataFrame([axis_values(r) for r in readings])
    assert literal_mask(df, baseline(rd)).tolist() == [r == lit for r in readings]
