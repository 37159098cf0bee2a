#include "formation/dds/node.h"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>

namespace formation::dds {

using eprosima::fastrtps::types::ReturnCode_t;

Node::Node(const std::string& name, const std::string& qos_file, int domain, Transport transport)
    : transport_(transport) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(qos_file) != ReturnCode_t::RETCODE_OK)
    throw DdsError("cannot load the QoS profiles " + qos_file);
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile("formation_participant", qos) != ReturnCode_t::RETCODE_OK)
    throw DdsError(qos_file + ": no participant profile 'formation_participant'");
  qos.name(name);
  if (transport == Transport::kUdp) {
    qos.transport().use_builtin_transports = false;
    qos.transport().user_transports.push_back(std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
  }
  participant_ = factory->create_participant(domain, qos);
  if (!participant_) throw DdsError("cannot create the DDS participant on domain " + std::to_string(domain));
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) throw DdsError("cannot create the publisher or subscriber");
}

Node::~Node() {
  if (participant_) {
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
}

}  // namespace formation::dds
