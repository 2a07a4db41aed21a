# mk/python.mk - the Python tools' virtual environment and their pytest suite.
#
#   $(BUILD)/venv/.stamp   python3 -m venv $(BUILD)/venv + pip install -r tools/requirements.txt
#                          (redone when tools/requirements.txt changes)
#   VENV_PY                the venv's interpreter, for recipes that run Python tools
#
# make test runs tests/tools/py/run_pytest.sh (pytest on tests/tools/py through VENV_PY) after the
# CMocka binaries; plain make builds the venv (HOST_EXTRA). Needs python3 with the venv module
# (Debian: python3-venv) and access to PyPI for the first install.

PYTHON3         ?= python3
PY_REQUIREMENTS := tools/requirements.txt
VENV_DIR        := $(BUILD)/venv
VENV_PY         := $(VENV_DIR)/bin/python
VENV_STAMP      := $(VENV_DIR)/.stamp

# run_pytest.sh reads VENV_PY from the environment.
export VENV_PY

$(VENV_STAMP): $(PY_REQUIREMENTS)
	@echo "  VENV $(VENV_DIR) ($(PY_REQUIREMENTS))"
	$(Q)test -x $(VENV_PY) || $(PYTHON3) -m venv $(VENV_DIR) || \
	  { echo "python.mk: '$(PYTHON3) -m venv' failed: install the venv module (Debian: apt-get install python3-venv)"; \
	    rm -rf $(VENV_DIR); exit 1; }
	$(Q)$(VENV_PY) -m pip install --quiet --disable-pip-version-check -r $(PY_REQUIREMENTS)
	@# comby (universalmutator's) pulls in PyPI's 'typing' 3.7 backport; meshcat starts its server
	@# with PYTHONPATH = site-packages, where that typing.py shadows the standard library's and the
	@# server dies on import (test_viz). Python 3 has typing: the backport goes.
	$(Q)$(VENV_PY) -m pip uninstall --quiet --disable-pip-version-check -y typing 2>/dev/null || true
	$(Q)touch $@

.PHONY: venv
venv: $(VENV_STAMP)

# needs every firmware module (FW_FULL, top-level Makefile)
ifneq ($(FW_FULL),)
EXTRA_TEST_SCRIPTS += tests/tools/py/run_pytest.sh
endif
HOST_EXTRA         += $(VENV_STAMP)

# The top-level Makefile includes mk/*.mk after host-all's prerequisite list was expanded, so the
# HOST_EXTRA entry above does not reach plain `make`: name the venv there directly.
host-all: $(VENV_STAMP)
