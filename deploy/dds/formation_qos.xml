<?xml version="1.0" encoding="UTF-8"?>
<!-- QoS of every formation process (agents, ground station). Loaded
     explicitly by formation::dds::Node; see docs/distributed.md.
     Liveliness: a writer that stops asserting itself for 1 s is noticed
     (Fast DDS's default lease is 20 s); participants announce every 0.5 s
     with a 10 s lease: long enough that a paused or briefly cut-off process
     keeps its matches (a 2 s lease dropped every participant after a 5 s
     pause, and rediscovering ~20 endpoints each took seconds), while loss
     is detected from writer liveliness and sample age (docs/faults.md). Deadline: every UAV publishes its state, plan and
     prices at least every 2 s (Node raises it to 3 dt for long periods);
     a miss is counted by the readers. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="formation_participant">
      <rtps>
        <!-- 4 MiB socket buffers (the kernel caps them at net.core.rmem_max /
             wmem_max; docs/deployment.md). With the 208 KiB default, 24 agents
             over UDP overflowed the discovery servers' sockets (30 000 datagrams
             dropped on each server host during discovery) and discovery took
             23-47 s, once more than 60 s. Node gives its UDP-only transport the
             same sizes. -->
        <sendSocketBufferSize>4194304</sendSocketBufferSize>
        <listenSocketBufferSize>4194304</listenSocketBufferSize>
        <!-- Send buffers that grow on demand. Fast DDS 2.9.1 preallocates
             2 + one per reception thread and makes a sender wait for one to
             be returned. Agents that share a participant write at once, and a
             writer holding a buffer delivers to the process's own stream
             reader under that reader's lock, while the event thread holds
             the same lock and waits for a buffer to send an ACKNACK: with
             eight agents a process that deadlocked the process
             (docs/deployment.md, "Agents that share a process"). -->
        <allocation>
          <send_buffers>
            <dynamic>true</dynamic>
          </send_buffers>
        </allocation>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- The UAVs' streams: states, rounds (plan and prices). Reliable, deep
         enough for every round of a few steps, volatile (old rounds are
         useless). -->
    <data_writer profile_name="stream_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec></lease_duration>
          <announcement_period><nanosec>250000000</nanosec></announcement_period>
        </liveliness>
        <deadline><period><sec>2</sec></period></deadline>
      </qos>
    </data_writer>
    <data_reader profile_name="stream_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <!-- One stream for all UAVs, keyed by the UAV's id: an instance per
             UAV (at most 1000, model/scenario_file.cpp), each its 64 samples.
             Fast DDS's default is 10 instances. -->
        <resourceLimitsQos>
          <max_samples>65536</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec></lease_duration>
        </liveliness>
        <deadline><period><sec>2</sec></period></deadline>
      </qos>
    </data_reader>

    <!-- The agents' readers of the same streams: no liveliness lease and no
         deadline. Under a finite lease Fast DDS 2.9.1 re-asserts every
         automatic writer's liveliness on each sample a reader takes and
         re-arms the liveliness timer, and a deadline re-arms its own: two
         to four wake-ups of the event thread per sample, which on two cores
         cost the six-agent lockstep mission about 6 % of its wall time. An
         agent judges a neighbour silent from its samples (agent/dds_exchange.h);
         the ground station's reader keeps both (it follows each agent's
         liveliness and counts deadline misses). -->
    <data_reader profile_name="peer_stream_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>65536</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>

    <!-- Threats and commands: a late joiner gets the threat map and the
         commands so far (transient local). -->
    <data_writer profile_name="latched_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos>
        <!-- Threats are keyed by their slot in the map (at most 256, model/wire_bounds.h): room for all (the default is 10). -->
        <resourceLimitsQos>
          <max_samples>16384</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>16</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <!-- Agents notice a lost ground station within 1 s. -->
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec></lease_duration>
          <announcement_period><nanosec>250000000</nanosec></announcement_period>
        </liveliness>
      </qos>
    </data_writer>
    <data_reader profile_name="latched_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos>
        <!-- Threats are keyed by their slot in the map (at most 256, model/wire_bounds.h): room for all (the default is 10). -->
        <resourceLimitsQos>
          <max_samples>16384</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>16</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec></lease_duration>
        </liveliness>
      </qos>
    </data_reader>
  </profiles>
</dds>
