"""The rig protocol on DDS (cyclonedds, ROS 2's default middleware): one participant per process
on a domain, topics under a namespace as ROS 2 names them.

ROS 2 topic `/<namespace>/<name>` is DDS topic `rt/<namespace>/<name>`; every topic is reliable,
keep-last 10 (ROS 2's default QoS), so `ros2 topic echo` and a lab's nodes read and write them
unchanged. Topics (types in hardware.messages):

- `block_pose`     PoseStamped   rig -> stage, at the tracker's rate, stamped at capture
- `pusher_pose`    PoseStamped   rig -> stage, the pusher's centre, stamped at measurement
- `pusher_command` TwistStamped  stage -> rig, the pusher's velocity in the world frame
- `rig_status`     Status        rig -> stage, heartbeat at `STATUS_RATE_HZ`
- `stage_status`   Status        stage -> rig, heartbeat at `STATUS_RATE_HZ`

`loopback=True` confines discovery to 127.0.0.1 with multicast off (a simulated rig on this
host; CI has no multicast); `loopback=False` leaves discovery to CYCLONEDDS_URI, as a lab's
ROS 2 system is configured.
"""
from __future__ import annotations

from cyclonedds.core import Policy, Qos
from cyclonedds.domain import Domain, DomainParticipant
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration

from hardware.messages import PoseStamped, Status, TwistStamped

TOPICS = {"block_pose": PoseStamped, "pusher_pose": PoseStamped,
          "pusher_command": TwistStamped, "rig_status": Status, "stage_status": Status}
STATUS_RATE_HZ = 10.0
LOOPBACK_CONFIG = (
    '<CycloneDDS><Domain id="any"><General><Interfaces><NetworkInterface name="lo"/>'
    '</Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery><Peers>'
    '<Peer address="127.0.0.1"/></Peers><ParticipantIndex>auto</ParticipantIndex>'
    '<MaxAutoParticipantIndex>40</MaxAutoParticipantIndex></Discovery></Domain></CycloneDDS>')
_DOMAINS: dict[int, Domain] = {}  # kept alive: the participant's configuration


class Bus:
    """The protocol's topics on DDS domain `domain` under `namespace`."""

    def __init__(self, domain: int, namespace: str, loopback: bool = True):
        if loopback and domain not in _DOMAINS:
            _DOMAINS[domain] = Domain(domain, LOOPBACK_CONFIG)
        self.participant = DomainParticipant(domain)
        self.namespace = namespace.strip("/")
        self._qos = Qos(Policy.Reliability.Reliable(duration(seconds=1)),
                        Policy.History.KeepLast(10))
        self._topics: dict[str, Topic] = {}

    def topic_name(self, name: str) -> str:
        return f"rt/{self.namespace}/{name}" if self.namespace else f"rt/{name}"

    def _topic(self, name: str) -> Topic:
        if name not in TOPICS:
            raise KeyError(f"unknown topic {name!r}; the protocol's topics: {', '.join(TOPICS)}")
        if name not in self._topics:
            self._topics[name] = Topic(self.participant, self.topic_name(name), TOPICS[name])
        return self._topics[name]

    def writer(self, name: str) -> DataWriter:
        return DataWriter(self.participant, self._topic(name), qos=self._qos)

    def reader(self, name: str) -> DataReader:
        return DataReader(self.participant, self._topic(name), qos=self._qos)


def take(reader: DataReader) -> list:
    """Every sample waiting on `reader`, oldest first (the writer's disposals left out)."""
    out = []
    while True:
        batch = reader.take(N=64)
        if not batch:
            return out
        out += [s for s in batch if not type(s).__name__ == "InvalidSample"]
