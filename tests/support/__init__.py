"""What the tests share beyond pytest's fixtures (tests/conftest.py): where the checkout
and its build are, the project's FMUs as the tests see them, minimal and raw FMI 2.0 and
3.0 masters, the bad-input matrix, the C driver and the wine master, and the helpers the
tests run as child processes (`python -m support.<name>` from tests/). pytest.ini puts
tests/ on the path, so a test imports them as `from support.fmus import FMUS`."""
