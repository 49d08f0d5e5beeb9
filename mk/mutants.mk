# mk/mutants.mk — `make mutants`: planted bugs that the tests must catch (scripts/mutants.py).
# Each mutant is applied to a copy of the working tree, its test binaries are built (host
# profile, -j2) and run: "killed" when a test fails, "survived" when all pass; the target
# fails if any survived or an anchor no longer matches. Not part of `make test` (it builds
# the core and the named tests once more). MUTANTS_ARGS passes options and mutant ids, e.g.
#   make mutants MUTANTS_ARGS="--profile san"      make mutants MUTANTS_ARGS="--check"
#   make mutants MUTANTS_ARGS="alpha-test-half wrap-u-as-v-spans"
MUTANTS_ARGS ?=

.PHONY: mutants
mutants: ## plant each known bug in a copy of the tree and run its tests: every one must be killed
	@python3 scripts/mutants.py --jobs 2 $(MUTANTS_ARGS)
