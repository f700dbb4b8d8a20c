# cmake -P script: boots the board image under QEMU for a moment with USART1 captured to a file,
# then decodes the capture. QEMU models neither the RCC nor a seam tracker, so the image must
# fall back to the HSI, announce itself configured, and send telemetry from idle with the
# torch off. Variables: QEMU, IMAGE, DUMP (wmm-wire-dump), OUT.
foreach(v QEMU IMAGE DUMP OUT)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "board_smoke: ${v} not set")
  endif()
endforeach()
if(NOT EXISTS "${DUMP}")
  message(FATAL_ERROR "board_smoke: ${DUMP} not found; build the host preset first")
endif()
file(REMOVE "${OUT}")
execute_process(COMMAND "${QEMU}" -M netduinoplus2 -display none -monitor none -nodefaults
                        -serial file:${OUT} -kernel "${IMAGE}"
                TIMEOUT 3 RESULT_VARIABLE rc)
execute_process(COMMAND "${DUMP}" "${OUT}" OUTPUT_VARIABLE summary RESULT_VARIABLE drc)
message(STATUS "QEMU: ${rc}")
message(STATUS "${summary}")
if(NOT drc EQUAL 0)
  message(FATAL_ERROR "board_smoke: wmm-wire-dump failed (${drc})")
endif()
