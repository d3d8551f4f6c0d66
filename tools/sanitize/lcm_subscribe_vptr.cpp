#include <lcm/lcm-cpp.hpp>
#include <cstdio>
struct H {
  int n = 0;
  void raw(const lcm::ReceiveBuffer* rb, const std::string&) { n += rb->data_size > 0; std::printf("handler this=%p\n", (void*)this); }
};
int main() {
  lcm::LCM lcm("udpm://239.255.76.67:7899?ttl=0");
  H h;
  lcm::Subscription* s = lcm.subscribe("X", &H::raw, &h);
  std::fprintf(stderr, "subscription %p, handler object %p\n", (void*)s, (void*)&h);
  const char data[4] = {1, 2, 3, 4};
  lcm.publish("X", data, 4);
  lcm.handleTimeout(500);
  return 0;
}
