# robotplay: `make demo` (main job) and `make test` (test suite) create .venv first.
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
OUT    ?= out

.PHONY: venv demo test lint bench recordings results clean
venv: $(STAMP)

$(STAMP): pyproject.toml
	@set -e; \
	if [ ! -x $(PY) ]; then \
	  base=$$(bash tools/find_python.sh); \
	  echo "creating $(VENV) with $$base"; \
	  "$$base" -m venv $(VENV); \
	fi; \
	$(PY) -m pip install --quiet --upgrade pip; \
	$(PY) -m pip install --quiet -e '.[test]'; \
	touch $(STAMP)

demo: $(STAMP)
	$(VENV)/bin/robotplay demo --out $(OUT)/demo

test: $(STAMP)
	@$(PY) -m pytest -q -n auto --dist worksteal --durations=10 tests; rc=$$?; \
	if [ $$rc -eq 5 ]; then echo "error: the test suite collected no test"; exit 1; fi; exit $$rc

lint: $(STAMP)
	$(VENV)/bin/ruff check .

recordings: $(STAMP)
	$(PY) tools/record_skills.py --task book_grasp --task handover_grasp --task box_place:1 --out $(OUT)/recordings --workers 2
	@mkdir -p $(OUT)/recordings/hierarchy
	$(VENV)/bin/robotplay execute --model benchmarks/results/hierarchy/drop_into_box --state open --seed 1 --greedy --record $(OUT)/recordings/hierarchy/drop_into_box.html
	$(VENV)/bin/robotplay execute --model benchmarks/results/hierarchy/lean_against_wall --state top --seed 1 --greedy --record $(OUT)/recordings/hierarchy/lean_against_wall.html

results: $(STAMP)
	$(PY) tools/make_results.py
	$(PY) tools/cli_docs.py

bench: $(STAMP)
	for b in benchmarks/*.py; do $(PY) $$b || exit 1; done

clean:
	rm -rf $(VENV) $(OUT) .pytest_cache
