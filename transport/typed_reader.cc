#include "transport/typed_reader.h"

#include <fmt/format.h>

#include <thread>

namespace tagfleet::transport {

StatusOr<ReaderEndpoint> ReaderEndpoint::Create(const Participant& participant,
                                                const dds_topic_descriptor_t& descriptor,
                                                std::string_view topic, const QosProfile& qos,
                                                std::string_view partition) {
  return Create(participant, descriptor, topic, qos,
                std::vector<std::string>{std::string(partition)});
}

StatusOr<ReaderEndpoint> ReaderEndpoint::Create(const Participant& participant,
                                                const dds_topic_descriptor_t& descriptor,
                                                std::string_view topic, const QosProfile& qos,
                                                const std::vector<std::string>& partitions) {
  ReaderEndpoint endpoint;
  endpoint.topic_name_ = std::string(topic);
  const std::string& name = endpoint.topic_name_;
  QosPtr dds_qos = MakeQos(qos, partitions);

  TAGFLEET_ASSIGN_OR_RETURN(
      DdsEntity topic_entity,
      DdsEntity::FromCreate(
          dds_create_topic(participant.handle(), &descriptor, name.c_str(), dds_qos.get(), nullptr),
          fmt::format("dds_create_topic({})", name)));
  endpoint.topic_ = std::move(topic_entity);

  TAGFLEET_ASSIGN_OR_RETURN(
      DdsEntity reader,
      DdsEntity::FromCreate(
          dds_create_reader(participant.handle(), endpoint.topic_.get(), dds_qos.get(), nullptr),
          fmt::format("dds_create_reader({})", name)));
  endpoint.reader_ = std::move(reader);

  TAGFLEET_ASSIGN_OR_RETURN(
      DdsEntity condition,
      DdsEntity::FromCreate(dds_create_readcondition(endpoint.reader_.get(), DDS_ANY_STATE),
                            fmt::format("dds_create_readcondition({})", name)));
  endpoint.read_condition_ = std::move(condition);

  TAGFLEET_ASSIGN_OR_RETURN(
      DdsEntity waitset,
      DdsEntity::FromCreate(dds_create_waitset(participant.handle()), "dds_create_waitset"));
  endpoint.waitset_ = std::move(waitset);
  TAGFLEET_RETURN_IF_ERROR(
      DdsCheck(dds_waitset_attach(endpoint.waitset_.get(), endpoint.read_condition_.get(), 0),
               "dds_waitset_attach(" + name + ")"));
  return endpoint;
}

StatusOr<bool> ReaderEndpoint::WaitForData(std::chrono::milliseconds timeout) const {
  const dds_return_t rc = dds_waitset_wait(waitset_.get(), nullptr, 0, DDS_MSECS(timeout.count()));
  if (rc < 0) return DdsError(rc, "dds_waitset_wait(" + topic_name_ + ")");
  return rc > 0;
}

StatusOr<uint32_t> ReaderEndpoint::MatchedWriters() const {
  dds_subscription_matched_status_t status{};
  const dds_return_t rc = dds_get_subscription_matched_status(reader_.get(), &status);
  if (rc < 0) return DdsError(rc, "dds_get_subscription_matched_status(" + topic_name_ + ")");
  return status.current_count;
}

Status ReaderEndpoint::WaitForWriters(uint32_t count, std::chrono::milliseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    TAGFLEET_ASSIGN_OR_RETURN(uint32_t matched, MatchedWriters());
    if (matched >= count) return Status::Ok();
    if (std::chrono::steady_clock::now() >= deadline) {
      return UnavailableError(fmt::format("{}: {} of {} writers matched after {} ms", topic_name_,
                                          matched, count, timeout.count()));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

StatusOr<MatchedWriter> ReaderEndpoint::FindMatchedWriter(dds_instance_handle_t writer) const {
  dds_builtintopic_endpoint_t* data = dds_get_matched_publication_data(reader_.get(), writer);
  if (data == nullptr) {
    return NotFoundError(fmt::format("{}: writer {:x} is not matched", topic_name_, writer));
  }
  MatchedWriter out;
  out.participant = data->participant_instance_handle;
  uint32_t n = 0;
  char** names = nullptr;
  if (dds_qget_partition(data->qos, &n, &names)) {
    for (uint32_t i = 0; i < n; ++i) {
      out.partitions.emplace_back(names[i]);
      dds_free(names[i]);
    }
    dds_free(names);
  }
  dds_builtintopic_free_endpoint(data);
  return out;
}

}  // namespace tagfleet::transport
