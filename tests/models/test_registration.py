"""The Registration model's kernel fields: the memory budget's default is the core's."""

from tsreg_cli.cpd.memory import DEFAULT_BUDGET, DEFAULT_BUDGET_GIB, budget_of
from tsreg_cli.cpd.options import NonRigidOptions
from tsreg_cli.models import Registration, RegistrationParams


def test_the_files_default_budget_is_the_cores() -> None:
    """The model states the default without importing the numerical core; they must agree."""
    assert RegistrationParams().memory_budget == DEFAULT_BUDGET_GIB
    assert budget_of(RegistrationParams().memory_budget) == DEFAULT_BUDGET
    assert NonRigidOptions().memory_budget == DEFAULT_BUDGET


def test_the_schema_documents_the_kernel_rank_and_budget() -> None:
    schema = Registration.model_json_schema()
    assert "rank" in schema["properties"] and "rank" not in schema.get("required", [])
    params = schema["$defs"]["RegistrationParams"]["properties"]["memory_budget"]
    assert params["default"] == 2.0 and "same on every machine" in params["description"]
