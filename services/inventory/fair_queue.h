#ifndef TAGFLEET_SERVICES_INVENTORY_FAIR_QUEUE_H_
#define TAGFLEET_SERVICES_INVENTORY_FAIR_QUEUE_H_

#include <cstddef>
#include <deque>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>

namespace tagfleet::inventory {

// Why Offer refused an item.
enum class OfferResult { kQueued, kClientFull, kTooManyClients };

// Pending work per client, served round-robin: one item of each waiting client in turn, so a
// client that floods the service only lengthens its own queue. Each client may have at most
// `per_client_cap` items waiting and at most `max_clients` clients may be waiting at once; the
// caller answers whatever Offer refuses (with "busy, retry"), which keeps memory bounded and
// tells a flooding client to slow down. Not thread-safe.
template <typename Item>
class FairQueue {
 public:
  FairQueue(size_t per_client_cap, size_t max_clients)
      : per_client_cap_(per_client_cap < 1 ? 1 : per_client_cap),
        max_clients_(max_clients < 1 ? 1 : max_clients) {}

  OfferResult Offer(const std::string& client, Item item) {
    auto it = queues_.find(client);
    if (it == queues_.end()) {
      if (queues_.size() >= max_clients_) return OfferResult::kTooManyClients;
      it = queues_.emplace(client, std::deque<Item>()).first;
      ring_.push_back(client);
    } else if (it->second.size() >= per_client_cap_) {
      return OfferResult::kClientFull;
    }
    it->second.push_back(std::move(item));
    ++size_;
    return OfferResult::kQueued;
  }

  // The oldest item of the client whose turn it is; nullopt when nothing waits.
  std::optional<Item> Next() {
    if (ring_.empty()) return std::nullopt;
    std::string client = std::move(ring_.front());
    ring_.pop_front();
    auto it = queues_.find(client);
    Item item = std::move(it->second.front());
    it->second.pop_front();
    --size_;
    if (it->second.empty()) {
      queues_.erase(it);
    } else {
      ring_.push_back(std::move(client));
    }
    return item;
  }

  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  size_t num_clients() const { return queues_.size(); }
  size_t per_client_cap() const { return per_client_cap_; }
  size_t max_clients() const { return max_clients_; }

 private:
  size_t per_client_cap_;
  size_t max_clients_;
  std::unordered_map<std::string, std::deque<Item>> queues_;
  std::deque<std::string> ring_;  // Clients with waiting items, in serving order.
  size_t size_ = 0;
};

}  // namespace tagfleet::inventory

#endif  // TAGFLEET_SERVICES_INVENTORY_FAIR_QUEUE_H_
