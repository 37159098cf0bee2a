#pragma once
// DDS Security for one participant (docs/security.md): the files of its
// identity in a keystore made by deploy/keystore.sh, checked before the
// participant is created so that a wrong keystore is refused with the file
// and the reason (Fast DDS itself would only fail to create the
// participant), and the properties that turn on Fast DDS's builtin
// plugins: PKI-DH authentication, Access-Permissions, AES-GCM-GMAC.

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <optional>
#include <stdexcept>
#include <string>

namespace formation::dds {

class SecurityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The absolute paths of one participant's security documents.
struct Credentials {
  std::string ca;           // identity and permissions CA
  std::string certificate;  // the participant's identity
  std::string private_key;
  std::string governance;   // signed (S/MIME)
  std::string permissions;  // signed (S/MIME)
};

// The credentials of `participant` (ground_station, uav<k>) in `keystore`,
// checked: every file readable; the certificate issued by the keystore's CA
// to CN=participant, valid now, and matching the key; the governance and
// the permissions signed by the CA and the permissions granted to this
// participant. Throws SecurityError naming the file and what is wrong.
Credentials load_credentials(const std::string& keystore, const std::string& participant);

// A program's --security: nothing to do for an empty `keystore`, else the
// credentials of `participant` into `credentials`; false (the refusal
// logged, for the program to exit 2) when the keystore is refused.
bool load_security_option(const std::string& keystore, const std::string& participant,
                          std::optional<Credentials>& credentials);

// Turns security on in `qos` with these credentials.
void enable_security(const Credentials& credentials, eprosima::fastdds::dds::DomainParticipantQos& qos);

}  // namespace formation::dds
