"""One source of truth for the ranges of settings: constructors and the validator say the same thing."""

import dataclasses

import pytest

from selfteach import ranges
from selfteach.adaptation import OPTIMIZERS, Adaptation
from selfteach.development import CRITERIA, Development
from selfteach.network import OUTPUT_ACTIVATIONS, GrowingMLP
from selfteach.selection import STRATEGIES, Selection
from selfteach.settings import ExperimentSettings
from selfteach.validation import settings_problems


def test_the_options_are_the_ones_the_code_implements():
    assert ranges.RULES["adaptation.optimizer"].options == OPTIMIZERS
    assert ranges.RULES["development.criterion"].options == CRITERIA
    assert ranges.RULES["selection.strategy"].options == STRATEGIES
    assert ranges.RULES["network.output_activation"].options == OUTPUT_ACTIVATIONS


def test_every_rule_names_a_setting_and_accepts_its_default():
    s = ExperimentSettings()
    for key in ranges.RULES:
        section, name = key.split(".")
        assert name in {f.name for f in dataclasses.fields(getattr(s, section))}, key
        assert ranges.problem(key, getattr(getattr(s, section), name)) is None, key


def _bad(rule):
    if rule.kind == "choice":
        return "nonsense"
    if rule.kind == "boolean":
        return "yes"
    if rule.low is not None:
        return rule.low - 1 if rule.kind == "integer" else (rule.low if rule.low_open else rule.low - 0.5)
    return float("nan")


BUILD = {
    "adaptation": lambda name, v: Adaptation(**{name: v}),
    "development": lambda name, v: Development(**{name: v}),
    "selection": lambda name, v: Selection(**{name: v}),
    "network": lambda name, v: GrowingMLP(3, 2, [2], **{name: v}),
}


@pytest.mark.parametrize("key", sorted(ranges.RULES))
def test_a_constructor_and_the_validator_refuse_a_bad_value_with_the_same_message(key):
    section, name = key.split(".")
    value = _bad(ranges.RULES[key])
    message = ranges.problem(key, value)
    assert message is not None and message.startswith(f"{key}: must be")
    with pytest.raises(ValueError) as info:
        BUILD[section](name, value)
    assert str(info.value) == message
    s = ExperimentSettings()
    setattr(getattr(s, section), name, value)
    assert message in settings_problems(s)
