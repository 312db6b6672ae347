"""pytest set-up: say which engine package and binary the tests run."""

import up_tplan


def pytest_report_header(config):
    return f"up_tplan from {up_tplan.__file__}; tplan binary {up_tplan.tplan_binary()}"
