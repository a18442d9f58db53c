# libFuzzer targets, one per parser or decoder (docs/fuzzing.md). Configured only with
# -DTAGFLEET_FUZZ=ON (scripts/fuzz.sh), which instruments every library with
# -fsanitize=fuzzer-no-link,address,undefined.
set(_d ${CMAKE_CURRENT_SOURCE_DIR})
set(TAGFLEET_FUZZERS "")

# tagfleet_fuzzer(NAME DEPS...): fuzz/NAME.cc with libFuzzer's main.
function(tagfleet_fuzzer name)
  add_executable(${name} ${_d}/${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set(TAGFLEET_FUZZERS ${TAGFLEET_FUZZERS} ${name} PARENT_SCOPE)
endfunction()

tagfleet_fuzzer(dataset_csv_fuzzer tagfleet_io)
tagfleet_fuzzer(rfid_jsonl_fuzzer tagfleet_io)
tagfleet_fuzzer(g2o_fuzzer tagfleet_io)
tagfleet_fuzzer(calibration_fuzzer tagfleet_io)
tagfleet_fuzzer(wal_record_fuzzer tagfleet_fingerprint_db)
tagfleet_fuzzer(snapshot_fuzzer tagfleet_fingerprint_db)
# The fuzzer feeds raw wire samples to transport's decoders, so it sees the generated types too.
tagfleet_fuzzer(dds_sample_fuzzer tagfleet_transport tagfleet_idl)

# The inventory's query logic and tag-map CSV, without its DDS service loop.
set(_inv ${PROJECT_SOURCE_DIR}/services/inventory)
add_library(tagfleet_fuzz_inventory STATIC ${_inv}/query_engine.cc ${_inv}/tag_store.cc
  ${_inv}/spatial_index.cc ${_inv}/tag_map_entries.cc ${_inv}/change_query.cc
  ${_inv}/change_log.cc)
target_include_directories(tagfleet_fuzz_inventory PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
target_link_libraries(tagfleet_fuzz_inventory PUBLIC tagfleet_io tagfleet_slam_core fmt::fmt)
tagfleet_fuzzer(inventory_query_fuzzer tagfleet_fuzz_inventory)

# DATA/mapper.json: the mapper's config codec and the method configuration schema it embeds.
set(_m ${PROJECT_SOURCE_DIR}/method)
add_library(tagfleet_fuzz_mapper_config STATIC
  ${PROJECT_SOURCE_DIR}/services/mapper/mapper_config.cc ${_m}/method_config.cc
  ${_m}/method_config_schema.cc ${_m}/config_schema.cc ${_m}/opposite_direction.cc
  ${_m}/method_pipeline.cc ${_m}/start_priors.cc)
target_include_directories(tagfleet_fuzz_mapper_config PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
target_link_libraries(tagfleet_fuzz_mapper_config PUBLIC tagfleet_slam tagfleet_io
  nlohmann_json::nlohmann_json fmt::fmt CLI11::CLI11 spdlog::spdlog)
tagfleet_fuzzer(mapper_config_fuzzer tagfleet_fuzz_mapper_config)

# Seeds for the record fuzzers from a real store (fuzz/corpus/{wal_record,snapshot}).
add_executable(db_seed_writer ${_d}/db_seed_writer.cc)
target_link_libraries(db_seed_writer PRIVATE tagfleet_fingerprint_db)
target_include_directories(db_seed_writer PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})

add_custom_target(fuzzers DEPENDS ${TAGFLEET_FUZZERS})
