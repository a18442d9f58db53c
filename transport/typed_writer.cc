#include "transport/typed_writer.h"

#include <fmt/format.h>

#include <thread>

namespace tagfleet::transport {

StatusOr<WriterEndpoint> WriterEndpoint::Create(const Participant& participant,
                                                const dds_topic_descriptor_t& descriptor,
                                                std::string_view topic, const QosProfile& qos,
                                                std::string_view partition) {
  const std::string name(topic);
  QosPtr dds_qos = MakeQos(qos, partition);
  TAGFLEET_ASSIGN_OR_RETURN(
      DdsEntity topic_entity,
      DdsEntity::FromCreate(
          dds_create_topic(participant.handle(), &descriptor, name.c_str(), dds_qos.get(), nullptr),
          fmt::format("dds_create_topic({})", name)));
  TAGFLEET_ASSIGN_OR_RETURN(
      DdsEntity writer,
      DdsEntity::FromCreate(
          dds_create_writer(participant.handle(), topic_entity.get(), dds_qos.get(), nullptr),
          fmt::format("dds_create_writer({})", name)));
  return WriterEndpoint(name, std::move(topic_entity), std::move(writer));
}

Status WriterEndpoint::WriteRaw(const void* sample) {
  return DdsCheck(dds_write(writer_.get(), sample), "dds_write(" + topic_name_ + ")");
}

Status WriterEndpoint::UnregisterRaw(const void* key_sample) {
  return DdsCheck(dds_unregister_instance(writer_.get(), key_sample),
                  "dds_unregister_instance(" + topic_name_ + ")");
}

StatusOr<uint32_t> WriterEndpoint::MatchedReaders() const {
  dds_publication_matched_status_t status{};
  const dds_return_t rc = dds_get_publication_matched_status(writer_.get(), &status);
  if (rc < 0) return DdsError(rc, "dds_get_publication_matched_status(" + topic_name_ + ")");
  return status.current_count;
}

Status WriterEndpoint::WaitForReaders(uint32_t count, std::chrono::milliseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    TAGFLEET_ASSIGN_OR_RETURN(uint32_t matched, MatchedReaders());
    if (matched >= count) return Status::Ok();
    if (std::chrono::steady_clock::now() >= deadline) {
      return UnavailableError(fmt::format("{}: {} of {} readers matched after {} ms", topic_name_,
                                          matched, count, timeout.count()));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

}  // namespace tagfleet::transport
