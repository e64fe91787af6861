ictus_add_test(test_synth
  SOURCES ScoreTest.cpp ConductorTest.cpp SynthDataTest.cpp RoomTest.cpp MasteringTest.cpp CodecTest.cpp
  LIBS ictus_synth ictus_metrics ictus_data ictus_audio)
