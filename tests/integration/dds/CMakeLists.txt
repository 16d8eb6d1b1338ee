flexmdo_test_program(dds_integration_test SOURCES dds_integration_test.cpp
  LINK flexmdo::echo_node flexmdo::test_support DEPENDS flexmdo_echo)

foreach(case
    RequestReply.TwoProcessesExchangeRequestAndReply
    RequestReply.WaitSettledWakesWhenAnyCallEndsAndNotBefore
    RequestReply.AShortRequestsReplyIsItsAcceptanceAndALongOneIsAccepted
    StateTopic.LateJoinerReceivesTransientLocalSample
    LargeSample.EightMegabytesArriveIntactOverShm
    LargeSample.EightMegabytesArriveIntactOverUdp
    LargeSample.EightMegabyteRequestAndReplyRoundTrip
    Workers.FiveHundredRequestsOverTwoWorkersAreEachAnsweredOnce
    Workers.APreferredWorkerIsAskedWhileItIsLiveAndAnotherWhenItIsGone
    Workers.AWorkerOfConcurrentRequestsComputesThemAtOnce
    Absent.RequestToServiceNotRunningFailsWithinTimeoutNamingIt
    Malformed.BadRequestsAreAnsweredWithErrorsAndServingGoesOn)
  string(REPLACE "." "_" name ${case})
  flexmdo_add_test(NAME dds_${name} AREA dds KIND integration TIMEOUT 90
    COMMAND $<TARGET_FILE:dds_integration_test> --gtest_filter=${case})
endforeach()

foreach(case
    Workers.WorkerKilledMidRequestIsReplacedByAnother
    Restart.EveryReplacementOfAKilledWorkerIsHeardAndAnswers
    Lifetime.AServiceStopsWhenTheProcessThatStartedItDies
    Lifetime.ClientsAndServersDestroyedWhileSamplesArriveEndCleanly)
  string(REPLACE "." "_" name ${case})
  flexmdo_add_test(NAME dds_${name} AREA dds KIND integration LABELS reliability TIMEOUT 90
    COMMAND $<TARGET_FILE:dds_integration_test> --gtest_filter=${case})
endforeach()

foreach(case
    Faults.WorkerThatAcceptsAndNeverAnswersIsLeftForAHealthyOne
    Faults.ForgedRepliesInAnotherWorkersNameAreNotBelieved
    Faults.HandlerPastItsDeadlineStopsAdvertisingUntilItEnds
    Faults.AHandlerPastItsDeadlineStallsAWorkerOfConcurrentRequests)
  string(REPLACE "." "_" name ${case})
  flexmdo_add_test(NAME dds_${name} AREA dds KIND integration LABELS reliability security TIMEOUT 90
    COMMAND $<TARGET_FILE:dds_integration_test> --gtest_filter=${case})
endforeach()

flexmdo_add_test(NAME dds_netns_discovery_server AREA dds KIND integration TIMEOUT 120
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/netns_discovery_server.sh)
set_tests_properties(dds_netns_discovery_server PROPERTIES RUN_SERIAL TRUE)

flexmdo_add_test(NAME dds_security AREA dds KIND integration LABELS security TIMEOUT 240
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/security.sh)
set_tests_properties(dds_security PROPERTIES RUN_SERIAL TRUE)

flexmdo_add_test(NAME dds_installed_tree_is_relocatable AREA dds KIND integration TIMEOUT 120
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/relocatable.sh)
