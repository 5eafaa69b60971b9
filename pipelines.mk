# The paper's experiments over sample_data/, stage by stage: make re-runs a stage only when its
# inputs changed. Each experiment is OUT/<scene>/<test>/, a run folder with the layout of
# `tsreg run` (tsreg_cli/pipeline/folder.py); tests/pipeline/test_makefile.py builds one with
# these rules and with `tsreg run` and requires the same files, byte for byte.
#
# OUT/<scene>/<test>/ runs tsreg's defaults, the settings the authors' code ran (each set
# normalised, the Cartesian baseline in the plane); OUT/text/<scene>/<test>/ the same pairs with
# the paper's text read literally (TEXT_FLAGS). Also, by `tsreg run`: OUT/demos/rope_straighten/
# (two straightening demonstrations, the best chosen per test), OUT/rope_knot/test_loop and
# test_loop-open (closed and open loop) and OUT/prealign/rope_straighten/ (--prealign).

SAMPLE := sample_data

.DELETE_ON_ERROR:

# files a recording consists of (a ROS 2 bag is a folder)
rec_files = $(if $(wildcard $(1)/metadata.yaml),$(wildcard $(1)/*),$(1))

# $(call tangents,DIR): DIR/<state>.tangent.json of every DIR/<state>.nodes.json
tangents = for f in $(1)/*.nodes.json; do $(TSREG) tangent $$f --out $${f%.nodes.json}.tangent.json || exit 1; done

# $(call extraction,RECORDING,CONFIG): the recipe of an extract folder (train/ or test/)
define extraction
$(TSREG) extract $(1) --config $(2) --out $(@D)
$(call tangents,$(@D))
endef

# $(call training,SCENE,TRAIN,CONFIG): the training recording is extracted once per scene
define training
$(OUT)/$(1)/train/demo.json: $(call rec_files,$(2)) $(3) | $(STAMP)
	$$(call extraction,$(2),$(3))
endef

TEXT_FLAGS := --no-normalize --tol 1e-5
TEXT_CARTESIAN := --cartesian 3d

# $(call experiment,NAME,TRAIN,TEST,CONFIG[,REGISTRATION FLAGS[,CARTESIAN-ONLY FLAGS]]): rules
# for OUT/NAME/{train,test,tangent,cartesian}; the training is the scene's (OUT/<scene>/train/)
define experiment
$(OUT)/$(1)/train/demo.json: $(OUT)/$(patsubst text/%,%,$(patsubst %/,%,$(dir $(1))))/train/demo.json
	mkdir -p $$(@D) && cp $$(<D)/*.json $$(@D)/
$(OUT)/$(1)/test/state_0.nodes.json: $(call rec_files,$(3)) $(4) | $(STAMP)
	$$(call extraction,$(3),$(4))
$(OUT)/$(1)/%/registration.json: $(OUT)/$(1)/train/demo.json $(OUT)/$(1)/test/state_0.nodes.json
	$(TSREG) register $(OUT)/$(1)/train/state_0.nodes.json $(OUT)/$(1)/test/state_0.nodes.json --space $$* $(5) $$(if $$(filter cartesian,$$*),$(6)) --out $$@
$(OUT)/$(1)/%/warp.json: $(OUT)/$(1)/train/demo.json $(OUT)/$(1)/test/state_0.nodes.json $(OUT)/$(1)/%/registration.json
	$(TSREG) warp $$(word 1,$$^) $$(word 2,$$^) --space $$* --registration $$(word 3,$$^) --plot $$(@D)/warp.png --title $(1) --out $$@
$(OUT)/$(1)/%/plan/manifest.json: $(OUT)/$(1)/%/warp.json
	$(TSREG) plan $$< --force --out $$(@D)
$(OUT)/$(1)/%/report.json: $(OUT)/$(1)/%/plan/manifest.json $(OUT)/$(1)/test/state_0.nodes.json
	@rm -f $$@
	$(TSREG) simulate $$(<D) --test $(OUT)/$(1)/test/state_0.nodes.json --plot $$(@D)/playback.png --title $(1) --out $$@ || test -s $$@
$(OUT)/$(1)/summary.json: $(foreach s,tangent cartesian,$(addprefix $(OUT)/$(1)/$(s)/,registration.json warp.json plan/manifest.json report.json))
	$(TSREG) summarize $$(@D) --experiment $(1) --train $(2) --test $(3)
endef

STRAIGHTEN_TESTS := test_1 test_2.mcap test_3
KNOT_TESTS := test
UNFOLD_TESTS := test_rotated.bag test_wide test_narrow
FOLD_TESTS := test_small.mcap test_large test_turned

name = $(basename $(1))
$(eval $(call training,rope_straighten,$(SAMPLE)/rope_straighten/train.bag,$(SAMPLE)/rope_straighten/extract.yaml))
$(eval $(call training,rope_knot,$(SAMPLE)/rope_knot/train.bag,$(SAMPLE)/rope_knot/extract.yaml))
$(eval $(call training,cloth_unfold,$(SAMPLE)/cloth_unfold/train.mcap,$(SAMPLE)/cloth_unfold/extract.yaml))
$(foreach t,$(STRAIGHTEN_TESTS),$(eval $(call experiment,rope_straighten/$(call name,$(t)),$(SAMPLE)/rope_straighten/train.bag,$(SAMPLE)/rope_straighten/$(t),$(SAMPLE)/rope_straighten/extract.yaml)))
$(foreach t,$(KNOT_TESTS),$(eval $(call experiment,rope_knot/$(call name,$(t)),$(SAMPLE)/rope_knot/train.bag,$(SAMPLE)/rope_knot/$(t),$(SAMPLE)/rope_knot/extract.yaml)))
$(foreach t,$(UNFOLD_TESTS),$(eval $(call experiment,cloth_unfold/$(call name,$(t)),$(SAMPLE)/cloth_unfold/train.mcap,$(SAMPLE)/cloth_unfold/$(t),$(SAMPLE)/cloth_unfold/extract.yaml)))
# Cloth folding: the test cloths lie turned against the training (up to 15 degrees): the
# demonstration is turned onto each first (--prealign), or the warp would turn the bottom layer
# the other arm holds.
$(eval $(call training,cloth_fold,$(SAMPLE)/cloth_fold/train.bag,$(SAMPLE)/cloth_fold/extract.yaml))
$(foreach t,$(FOLD_TESTS),$(eval $(call experiment,cloth_fold/$(call name,$(t)),$(SAMPLE)/cloth_fold/train.bag,$(SAMPLE)/cloth_fold/$(t),$(SAMPLE)/cloth_fold/extract.yaml,--prealign)))
# the same pairs with the paper's text read literally
$(foreach t,$(STRAIGHTEN_TESTS),$(eval $(call experiment,text/rope_straighten/$(call name,$(t)),$(SAMPLE)/rope_straighten/train.bag,$(SAMPLE)/rope_straighten/$(t),$(SAMPLE)/rope_straighten/extract.yaml,$(TEXT_FLAGS),$(TEXT_CARTESIAN))))
$(foreach t,$(KNOT_TESTS),$(eval $(call experiment,text/rope_knot/$(call name,$(t)),$(SAMPLE)/rope_knot/train.bag,$(SAMPLE)/rope_knot/$(t),$(SAMPLE)/rope_knot/extract.yaml,$(TEXT_FLAGS),$(TEXT_CARTESIAN))))
$(foreach t,$(UNFOLD_TESTS),$(eval $(call experiment,text/cloth_unfold/$(call name,$(t)),$(SAMPLE)/cloth_unfold/train.mcap,$(SAMPLE)/cloth_unfold/$(t),$(SAMPLE)/cloth_unfold/extract.yaml,$(TEXT_FLAGS),$(TEXT_CARTESIAN))))

# $(call whole_run,NAME,RECORDINGS,FLAGS): OUT/NAME by `tsreg run` in one go (several trainings,
# a closed-loop test recording, options the stage recipes above do not take)
define whole_run
$(OUT)/$(1)/summary.json: $(foreach r,$(2),$(call rec_files,$(r))) | $(STAMP)
	@rm -f $$@
	$(TSREG) run $(2) --out $$(@D) $(3) || test -s $$@  # exit 1: a space fails, the folder is whole
endef

STRAIGHTEN_TRAINS := $(SAMPLE)/rope_straighten/train.bag $(SAMPLE)/rope_straighten/train_2.bag
$(foreach t,$(STRAIGHTEN_TESTS),$(eval $(call whole_run,demos/rope_straighten/$(call name,$(t)),$(STRAIGHTEN_TRAINS) $(SAMPLE)/rope_straighten/$(t))))
$(foreach t,$(STRAIGHTEN_TESTS),$(eval $(call whole_run,prealign/rope_straighten/$(call name,$(t)),$(SAMPLE)/rope_straighten/train.bag $(SAMPLE)/rope_straighten/$(t),--prealign)))
$(eval $(call whole_run,rope_knot/test_loop,$(SAMPLE)/rope_knot/train.bag $(SAMPLE)/rope_knot/test_loop.bag))
$(eval $(call whole_run,rope_knot/test_loop-open,$(SAMPLE)/rope_knot/train.bag $(SAMPLE)/rope_knot/test_loop.bag,--open-loop))

STRAIGHTEN_RUNS := $(foreach t,$(STRAIGHTEN_TESTS),$(OUT)/rope_straighten/$(call name,$(t)))
KNOT_RUNS := $(foreach t,$(KNOT_TESTS),$(OUT)/rope_knot/$(call name,$(t)))
UNFOLD_RUNS := $(foreach t,$(UNFOLD_TESTS),$(OUT)/cloth_unfold/$(call name,$(t)))
FOLD_RUNS := $(foreach t,$(FOLD_TESTS),$(OUT)/cloth_fold/$(call name,$(t)))
TEXT_RUNS := $(addprefix $(OUT)/text/,$(patsubst $(OUT)/%,%,$(STRAIGHTEN_RUNS) $(KNOT_RUNS) $(UNFOLD_RUNS)))
DEMO_RUNS := $(foreach t,$(STRAIGHTEN_TESTS),$(OUT)/demos/rope_straighten/$(call name,$(t)))
PREALIGN_RUNS := $(foreach t,$(STRAIGHTEN_TESTS),$(OUT)/prealign/rope_straighten/$(call name,$(t)))
LOOP_RUNS := $(OUT)/rope_knot/test_loop $(OUT)/rope_knot/test_loop-open
ALL_RUNS := $(STRAIGHTEN_RUNS) $(KNOT_RUNS) $(UNFOLD_RUNS) $(FOLD_RUNS) $(TEXT_RUNS) $(DEMO_RUNS) $(PREALIGN_RUNS) $(LOOP_RUNS)

$(OUT)/straighten.md: $(addsuffix /summary.json,$(STRAIGHTEN_RUNS))
	$(TSREG) report $(STRAIGHTEN_RUNS) --out $@
$(OUT)/knot.md: $(addsuffix /summary.json,$(KNOT_RUNS) $(LOOP_RUNS))
	$(TSREG) report $(KNOT_RUNS) $(LOOP_RUNS) --out $@
$(OUT)/unfold.md: $(addsuffix /summary.json,$(UNFOLD_RUNS))
	$(TSREG) report $(UNFOLD_RUNS) --out $@
$(OUT)/fold.md: $(addsuffix /summary.json,$(FOLD_RUNS))
	$(TSREG) report $(FOLD_RUNS) --out $@
$(OUT)/REPORT.md: $(addsuffix /summary.json,$(ALL_RUNS))
	$(TSREG) report $(ALL_RUNS) --out $@

# The pages of docs/results/ every number of the docs comes from (benchmarks/experiments.py:
# read from the run folders, never typed in; tests/results/test_experiments_page.py checks them
# against the runs the test suite makes).
RESULTS_DIR ?= docs/results
EXPERIMENTS_PAGE := $(PY) benchmarks/experiments.py

.PHONY: straighten knot unfold fold experiments
straighten: $(OUT)/straighten.md
knot: $(OUT)/knot.md
unfold: $(OUT)/unfold.md
fold: $(OUT)/fold.md
	$(EXPERIMENTS_PAGE) --fold $(FOLD_RUNS) --command 'make fold' --out $(RESULTS_DIR)/fold.md
experiments: $(OUT)/REPORT.md
	$(EXPERIMENTS_PAGE) --fold $(FOLD_RUNS) --command 'make experiments' --out $(RESULTS_DIR)/fold.md
	$(EXPERIMENTS_PAGE) $(ALL_RUNS) --command 'make experiments' --out $(RESULTS_DIR)/experiments.md
	@echo "report: $(OUT)/REPORT.md"
