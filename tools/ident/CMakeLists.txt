if(COMMAND irb140_label_tests)
  cmake_language(DEFER CALL irb140_label_tests) # ctest labels (cmake/test_labels.cmake)
endif()
# irb140-ident: identification of the dynamic parameters (docs/identification.md).
# The only part of the project that links Ceres.
find_package(Ceres REQUIRED)
if(NOT TARGET irb140_lcm)
  message(STATUS "irb140-ident: no LCM types (lcm_types/), skipped")
  return()
endif()
add_library(irb140_ident_core STATIC filter.cpp logio.cpp ident.cpp refine.cpp excite.cpp payload.cpp)
target_include_directories(irb140_ident_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(irb140_ident_core PUBLIC irb140 irb140_lcm Ceres::ceres Eigen3::Eigen)
target_compile_definitions(irb140_ident_core PUBLIC _POSIX_C_SOURCE=200809L)
add_executable(irb140-ident main.cpp)
target_link_libraries(irb140-ident PRIVATE irb140_ident_core)
install(TARGETS irb140-ident RUNTIME DESTINATION bin)

if(IRB140_BUILD_TESTS)
  add_executable(test_ident_filter test_filter.cpp)
  target_link_libraries(test_ident_filter PRIVATE irb140_ident_core)
  add_test(NAME ident.filter COMMAND test_ident_filter)
endif()

if(IRB140_BUILD_TESTS)
  set(_t ${PROJECT_SOURCE_DIR}/trajectories)
  set(_m ${PROJECT_SOURCE_DIR}/models)
  set(_id $<TARGET_FILE:irb140-ident>)
  set(_w ${CMAKE_CURRENT_BINARY_DIR})
  # synthetic logs (offline simulator, ideal drives: noise-free but for encoder quantisation)
  add_test(NAME ident.synth-ideal COMMAND irb140-ident synth -P ${_t}/excitation.yaml -o ${_w}/ideal.lcm)
  set_tests_properties(ident.synth-ideal PROPERTIES FIXTURES_SETUP ident_ideal)
  # base parameters within 0.5 % of the truth; every link physically consistent (the model is validated on save);
  # the exit status is the check
  add_test(NAME ident.recovery-ideal COMMAND sh -c "rm -f \"$2\" && \"$1\" identify \"$3\" --truth-model \"$4\" --max-base-error 0.5 -o \"$2\" --csv \"$2.csv\" && test -s \"$2\""
           sh ${_id} ${_w}/ideal-identified.yaml ${_w}/ideal.lcm ${_m}/irb140.yaml)
  set_tests_properties(ident.recovery-ideal PROPERTIES FIXTURES_REQUIRED ident_ideal)
  # the identified model reproduces the torques of a second trajectory: mean relative error of
  # the filtered torque prediction <= 0.5 %. The bound: the torque is linear in the base
  # parameters (tau = Y beta) and ident.recovery-ideal holds every base parameter within 0.5 %
  # of the truth, so the prediction error is at most 0.5 % of sum |Y_b beta_b|, which is the
  # RMS torque unless contributions cancel; the data are noise-free but for encoder
  # quantisation. A correct run gives 0.000 %. (The exit status is the check: no pass regex.)
  add_test(NAME ident.synth-validation COMMAND irb140-ident synth -P ${_t}/validation.yaml -o ${_w}/ideal-val.lcm --seed 5)
  set_tests_properties(ident.synth-validation PROPERTIES FIXTURES_SETUP ident_val)
  add_test(NAME ident.validate-ideal COMMAND irb140-ident validate ${_w}/ideal-val.lcm --model ${_w}/ideal-identified.yaml
           --max-mean-error 0.5)
  set_tests_properties(ident.validate-ideal PROPERTIES FIXTURES_REQUIRED "ident_ideal;ident_val" DEPENDS ident.recovery-ideal)
  # bad input: each is an error naming the problem, and no model file is written
  function(ident_bad name regex)
    string(REPLACE ";" " " faults "${ARGN}")
    add_test(NAME ident.bad-${name}
             COMMAND sh -c "rm -f \"$2\"; \"$1\" synth -P \"$3\" -o \"$2.lcm\" ${faults} >/dev/null || exit 1; \"$1\" identify \"$2.lcm\" -o \"$2\" && exit 1; test ! -e \"$2\" && echo no-model-written-ok"
                     sh ${_id} ${_w}/bad-${name}.yaml ${_t}/excitation.yaml)
    set_tests_properties(ident.bad-${name} PROPERTIES PASS_REGULAR_EXPRESSION "${regex}.*no-model-written-ok")
  endfunction()
  ident_bad(channel "no messages on channel IRB140_JOINT_STATE.*channels present: OTHER" --synth-channel OTHER)
  ident_bad(short "too short" --stop-at 2)
  ident_bad(gap "gap in the data" --gap-at 4)
  ident_bad(nonfinite "non-finite sample: torque\\[3\\]" --nan-at 3)
  add_test(NAME ident.bad-rank
           COMMAND sh -c "rm -f \"$2\"; \"$1\" synth -P \"$3\" -o \"$2.lcm\" >/dev/null || exit 1; \"$1\" identify \"$2.lcm\" -o \"$2\" && exit 1; test ! -e \"$2\" && echo no-model-written-ok"
                   sh ${_id} ${_w}/bad-rank.yaml ${_t}/thesis.yaml)
  set_tests_properties(ident.bad-rank PROPERTIES PASS_REGULAR_EXPRESSION "does not excite.*rank [0-9]+ of [0-9]+.*condition number.*no-model-written-ok")
  add_test(NAME ident.bad-missing-file COMMAND irb140-ident identify no/such/file.lcm)
  set_tests_properties(ident.bad-missing-file PROPERTIES WILL_FAIL TRUE)
  # the optimiser writes a program that the trajectory check accepts
  add_test(NAME ident.excite COMMAND irb140-ident excite --out ${_w}/excite-test.yaml --starts 1 --iterations 5
           -d ${_m}/irb140-drives.yaml -p realistic)
  set_tests_properties(ident.excite PROPERTIES PASS_REGULAR_EXPRESSION "irb140-ident excite: .*condition number")
  # realistic profile, offline: CTC with the nominal model + datasheet armature moves every
  # joint (the nominal model alone cannot move the wrist); the identified model's raw torque
  # prediction on a second trajectory is within 1.2x the injected current-noise floor
  set(_dr -d ${_m}/irb140-drives.yaml -p realistic)
  add_test(NAME ident.prior-realistic COMMAND irb140-ident prior ${_dr} -o ${_w}/prior-realistic.yaml)
  set_tests_properties(ident.prior-realistic PROPERTIES FIXTURES_SETUP ident_prior PASS_REGULAR_EXPRESSION "armature 1.671")
  add_test(NAME ident.synth-realistic COMMAND irb140-ident synth -P ${_t}/excitation.yaml -o ${_w}/realistic.lcm ${_dr}
           -m ${_w}/prior-realistic.yaml -c ctc --omega 100)
  add_test(NAME ident.synth-realistic-val COMMAND irb140-ident synth -P ${_t}/validation.yaml -o ${_w}/realistic-val.lcm
           ${_dr} -m ${_w}/prior-realistic.yaml -c ctc --omega 100 --seed 5)
  set_tests_properties(ident.synth-realistic ident.synth-realistic-val PROPERTIES FIXTURES_REQUIRED ident_prior
                       FIXTURES_SETUP ident_realistic)
  add_test(NAME ident.identify-realistic
           COMMAND sh -c "rm -f \"$2\" && \"$1\" identify \"$3\" -d \"$4/irb140-drives.yaml\" -p realistic -m \"$5\" -o \"$2\" --truth-model \"$4/irb140.yaml\" --truth-drives \"$4/irb140-drives.yaml\" --truth-profile realistic && test -s \"$2\" && echo model-file-ok"
           sh ${_id} ${_w}/realistic-identified.yaml ${_w}/realistic.lcm ${_m} ${_w}/prior-realistic.yaml)
  set_tests_properties(ident.identify-realistic PROPERTIES FIXTURES_REQUIRED "ident_prior;ident_realistic"
                       FIXTURES_SETUP ident_realistic_model PASS_REGULAR_EXPRESSION "equations kept \\(joints: [1-9][0-9]+ [1-9][0-9]+ [1-9][0-9]+ [1-9][0-9]+ [1-9][0-9]+ [1-9][0-9]+\\).*model written.*model-file-ok")
  add_test(NAME ident.noise-floor-realistic
           COMMAND irb140-ident validate ${_w}/realistic-val.lcm --model ${_w}/realistic-identified.yaml ${_dr}
                   --noise-drives ${_m}/irb140-drives.yaml --noise-profile realistic --max-noise-ratio 1.2)
  # (the exit status is the check: the ratio is tested after the table is printed)
  set_tests_properties(ident.noise-floor-realistic PROPERTIES FIXTURES_REQUIRED "ident_realistic;ident_realistic_model")
  # an option that does not apply to the command, or that needs another one, is refused with
  # a message naming the option, the command and why (never ignored)
  function(ident_refused name regex)
    add_test(NAME ident.refuse-${name} COMMAND irb140-ident ${ARGN})
    set_tests_properties(ident.refuse-${name} PROPERTIES WILL_FAIL TRUE)
    add_test(NAME ident.refuse-${name}-message COMMAND sh -c "\"$0\" \"$@\" && exit 1; exit 0" $<TARGET_FILE:irb140-ident> ${ARGN})
    set_tests_properties(ident.refuse-${name}-message PROPERTIES PASS_REGULAR_EXPRESSION "${regex}"
                         FAIL_REGULAR_EXPRESSION "time per stage|mean relative error|armature|samples")
  endfunction()
  ident_refused(base-error-without-truth
    "--max-base-error needs --truth-model \\(identify command\\): the base parameters are scored against the truth model only"
    identify ${_w}/ideal.lcm --max-base-error 0.5)
  ident_refused(noise-ratio-without-noise
    "--max-noise-ratio needs --noise-drives \\(validate command\\): the noise floor is computed from the noise drive file only"
    validate ${_w}/ideal-val.lcm --model ${_m}/irb140.yaml --max-noise-ratio 1.2)
  ident_refused(noise-ratio-on-identify
    "--max-noise-ratio does not apply to the identify command: it sets validate's gate against the noise floor \\(validate only\\)"
    identify ${_w}/ideal.lcm --max-noise-ratio 1.2)
  ident_refused(out-on-validate
    "--out does not apply to the validate command: it sets the file the command writes"
    validate ${_w}/ideal-val.lcm --model ${_m}/irb140.yaml -o ${_w}/refused.yaml)
  ident_refused(omega-without-ctc
    "--omega needs --controller ctc \\(synth command\\)"
    synth -P ${_t}/validation.yaml -o ${_w}/refused.lcm --omega 50)
  ident_refused(friction-on-synth
    "--friction does not apply to the synth command: it sets what prior copies from the drive file \\(prior only\\)"
    synth -P ${_t}/validation.yaml -o ${_w}/refused.lcm --friction)
  ident_refused(log-on-prior
    "the prior command takes no log file"
    prior -d ${_m}/irb140-drives.yaml -o ${_w}/refused.yaml ${_w}/ideal.lcm)
  # payload identification (docs/identification.md, "Payload"): 5 s of payload-excitation.yaml
  # under CTC w = 100 with the arm's known model (the plant's rigid bodies + the realistic drive
  # terms, prior --friction), on a plant carrying a payload the controller is not told about;
  # the realistic current noise and quantisation are in the log. The estimate's mass and each
  # COM coordinate must lie within 3 of its standard errors of the truth, and those 3-sigma
  # bounds within 5 % and 5 mm (the regular expression); the payload file is written.
  set(_pl ${PROJECT_SOURCE_DIR}/tests/data/payload)
  add_test(NAME ident.payload-known COMMAND irb140-ident prior ${_dr} --friction -o ${_w}/payload-known.yaml)
  set_tests_properties(ident.payload-known PROPERTIES FIXTURES_SETUP ident_payload_known)
  foreach(kg 0.5 3 6)
    add_test(NAME ident.payload-synth-${kg}kg
             COMMAND irb140-ident synth -P ${_t}/payload-excitation.yaml -o ${_w}/payload-${kg}kg.lcm ${_dr}
                     -m ${_w}/payload-known.yaml -c ctc --omega 100 --plant-payload ${_pl}/payload-${kg}kg.yaml)
    set_tests_properties(ident.payload-synth-${kg}kg PROPERTIES FIXTURES_REQUIRED ident_payload_known
                         FIXTURES_SETUP ident_payload_${kg})
    add_test(NAME ident.payload-${kg}kg
             COMMAND sh -c "rm -f \"$2\" && \"$1\" payload \"$3\" -m \"$4\" -d \"$5\" -p realistic -o \"$2\" --truth-payload \"$6\" --max-sigma 3 && test -s \"$2\" && echo payload-file-ok"
                     sh ${_id} ${_w}/payload-${kg}kg-identified.yaml ${_w}/payload-${kg}kg.lcm ${_w}/payload-known.yaml
                     ${_m}/irb140-drives.yaml ${_pl}/payload-${kg}kg.yaml)
    set_tests_properties(ident.payload-${kg}kg PROPERTIES FIXTURES_REQUIRED "ident_payload_known;ident_payload_${kg}"
      PASS_REGULAR_EXPRESSION "gate: every error within 3 sigma: mass \\+-[0-4]\\.[0-9]+ %, COM \\+-[0-4]\\.[0-9]+ [0-4]\\.[0-9]+ [0-4]\\.[0-9]+ mm: pass.*payload-file-ok")
  endforeach()
  # the same 3 kg log against the arm identified from the realistic excitation (ident.identify-realistic)
  # instead of the known arm: its model error widens the bounds, which stay within 5 % and 5 mm
  add_test(NAME ident.payload-3kg-identified-arm
           COMMAND sh -c "rm -f \"$2\" && \"$1\" payload \"$3\" -m \"$4\" -d \"$5\" -p realistic -o \"$2\" --truth-payload \"$6\" --max-sigma 3 && test -s \"$2\" && echo payload-file-ok"
                   sh ${_id} ${_w}/payload-3kg-identified-arm.yaml ${_w}/payload-3kg.lcm ${_w}/realistic-identified.yaml
                   ${_m}/irb140-drives.yaml ${_pl}/payload-3kg.yaml)
  set_tests_properties(ident.payload-3kg-identified-arm PROPERTIES
    FIXTURES_REQUIRED "ident_payload_known;ident_payload_3;ident_realistic_model"
    PASS_REGULAR_EXPRESSION "gate: every error within 3 sigma: mass \\+-[0-4]\\.[0-9]+ %, COM \\+-[0-4]\\.[0-9]+ [0-4]\\.[0-9]+ [0-4]\\.[0-9]+ mm: pass.*payload-file-ok")
  # only joint 1 moves: the payload is not determined; an error naming the condition number and
  # the weakest parameters, and no payload file
  add_test(NAME ident.payload-synth-unexcited
           COMMAND irb140-ident synth -P ${_pl}/joint1-only.yaml -o ${_w}/payload-unexcited.lcm ${_dr}
                   -m ${_w}/payload-known.yaml -c ctc --omega 100 --plant-payload ${_pl}/payload-3kg.yaml)
  set_tests_properties(ident.payload-synth-unexcited PROPERTIES FIXTURES_REQUIRED ident_payload_known
                       FIXTURES_SETUP ident_payload_unexcited)
  add_test(NAME ident.payload-unexcited
           COMMAND sh -c "rm -f \"$2\"; \"$1\" payload \"$3\" -m \"$4\" -o \"$2\" && exit 1; test ! -e \"$2\" && echo no-payload-written-ok"
                   sh ${_id} ${_w}/payload-unexcited.yaml ${_w}/payload-unexcited.lcm ${_w}/payload-known.yaml)
  set_tests_properties(ident.payload-unexcited PROPERTIES FIXTURES_REQUIRED "ident_payload_known;ident_payload_unexcited"
    PASS_REGULAR_EXPRESSION "does not determine the payload: condition number .*weakest direction: .*no-payload-written-ok")
  ident_refused(sigma-without-truth-payload
    "--max-sigma needs --truth-payload \\(payload command\\): the estimate is scored against the true payload only"
    payload ${_w}/ideal.lcm -m ${_m}/irb140.yaml --max-sigma 3)
  ident_refused(plant-payload-on-payload
    "--plant-payload does not apply to the payload command"
    payload ${_w}/ideal.lcm -m ${_m}/irb140.yaml --plant-payload ${_pl}/payload-3kg.yaml)
  # the controller uses it: the thesis trajectory, CTC w = 100, on the realistic drive terms
  # (irb140-sim -d), with the identified payload given to the controller (--payload): max TCP
  # error within 1.25x that of the controller told the true payload (scripts/payload.sh --quick,
  # known arm; the exit status is the check)
  add_test(NAME ident.payload-track
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/payload.sh --quick ${PROJECT_BINARY_DIR} ${_w}/payload-track)
  set_tests_properties(ident.payload-track PROPERTIES TIMEOUT 300)
  # end to end against the daemons (scripts/identify.sh --short): irb140-plant (realistic,
  # lockstep) + irb140-rt (lockstep, LCM log), identify from 20 s of excitation, validation
  # within 1.2x the noise floor, closing the loop (max TCP error of the identified model <= the
  # datasheet prior's and <= 1.05x the plant's true model's); the exit status is the check.
  # Ports: bus 47651..47656, LCM 8151..8156 (tools/ident/ owns bus 47600-47699, LCM 8100-8199;
  # scripts/identify.sh's default, make identify, uses 47601.., 8101..).
  if(TARGET irb140-plant AND TARGET irb140-rt)
    add_test(NAME ident.e2e-daemons
             COMMAND ${PROJECT_SOURCE_DIR}/scripts/identify.sh --short --port-base 47650 ${PROJECT_BINARY_DIR} ${_w}/e2e)
    set_tests_properties(ident.e2e-daemons PROPERTIES RUN_SERIAL TRUE TIMEOUT 300)
    # CSP on the realistic plant (docs/results.md, "Drive loops in CSP"): the drives' own 8 kHz
    # loops, the executive's torque offset the model's feed-forward (irb140/control/feedforward.h)
    # with the plant's true model (the datasheet prior + the drive file's friction). Lockstep:
    # exact figures, bounds 1.2x the measured. Realistic drives: 4.554 um. With the loops 4x
    # softer (profile realistic-soft) the feed-forward carries the tracking: 18.01 um with every
    # term; the same run fails its bound when a term is dropped: no torque offset 175.9 um,
    # no friction 87.4 um. (The lag lead changes 18.01 by < 0.1 um here: its check is
    # test_feedforward's closed form.) Ports: bus 47661..47664, LCM 8161..8164.
    add_test(NAME ident.true-model-realistic COMMAND irb140-ident prior ${_dr} --friction -o ${_w}/true-realistic.yaml)
    set_tests_properties(ident.true-model-realistic PROPERTIES FIXTURES_SETUP ident_true_model)
    set(_sys ${PROJECT_SOURCE_DIR}/rt/tests/system_run.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
    set(_csp --lockstep --drives ${_m}/irb140-drives.yaml --mode CSP -m ${_w}/true-realistic.yaml)
    add_test(NAME rt_csp_feedforward_realistic COMMAND ${_sys} 47661 8161 5.5 "--lockstep -p realistic" -- ${_csp} -p realistic)
    add_test(NAME rt_csp_feedforward_soft COMMAND ${_sys} 47662 8162 22 "--lockstep -p realistic-soft" -- ${_csp} -p realistic-soft)
    add_test(NAME rt_csp_soft_without_torque_offset
             COMMAND ${_sys} 47663 8163 22 "--lockstep -p realistic-soft" -- ${_csp} -p realistic-soft --feedforward none)
    add_test(NAME rt_csp_soft_without_friction_feedforward
             COMMAND ${_sys} 47664 8164 22 "--lockstep -p realistic-soft" -- ${_csp} -p realistic-soft --feedforward rigid,lag)
    set_tests_properties(rt_csp_feedforward_realistic rt_csp_feedforward_soft PROPERTIES FIXTURES_REQUIRED ident_true_model
      PASS_REGULAR_EXPRESSION "PASS" FAIL_REGULAR_EXPRESSION "FAIL:" LABELS system TIMEOUT 300)
    set_tests_properties(rt_csp_soft_without_torque_offset rt_csp_soft_without_friction_feedforward PROPERTIES
      FIXTURES_REQUIRED ident_true_model PASS_REGULAR_EXPRESSION "FAIL: max TCP error [0-9.]+ um > 22 um"
      FAIL_REGULAR_EXPRESSION "PASS:|did not complete|exited|no error figure" LABELS system TIMEOUT 300)
  endif()
endif()
