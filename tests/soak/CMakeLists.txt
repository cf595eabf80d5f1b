# The soak (soak.py): planet-server under ~30 s of mixed hostile load on loopback, then SIGTERM
# under load. Alone (RUN_SERIAL): it measures the server's peak RSS.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME Soak.MixedLoadStreamsAndSlowClientsThenSigtermUnderLoad
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/soak.py
                 $<TARGET_FILE:planet-server> --seconds 30)
set_tests_properties(Soak.MixedLoadStreamsAndSlowClientsThenSigtermUnderLoad PROPERTIES
                     TIMEOUT 180 RUN_SERIAL TRUE LABELS soak)
