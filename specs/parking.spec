# Parking: the article's "Parking" section (Kress-Gazit et al. 2008): the traffic-law formula
# of traffic.spec plus the input park; "drive around until you find a free parking space and
# then park". The comment directly above a line names the article formula it encodes.
#
# Bound by courteous.controllers from the deployed policy set:
#   Policies            the policy variable's domain: every deployed policy except the
#                       leaving composites (350 on the block with its 32 U-turn cells, the
#                       article's 306); value v is Policies[v]
#   Successors(p)       prepares-graph successors of p (SuccessorsOfPolicy_p)
#   InitialPolicy       entry policies;  LeftTurnPolicies, RightTurnPolicies
#   ParkPolicy          the 40 parking composites (one per space)
#   PreparesParkPolicy  the policies that prepare a parking composite (a flow cell next to a
#                       space); each one has a ParkPolicy among its Successors, so that
#                       O park -> O(| ParkPolicy) can always be met
#   VisitPolicy         8 policies, one per ring lane: where the car looks for a space
#
# The visit goal is the article's, literally: visit all 8 ring lanes infinitely often. On the
# block the clockwise (*_in) and counter-clockwise (*_out) ring lanes are joined by the bulb
# U-turns at the 4 signalised corners (courteous.policy.uturn; LeftTurnPolicies, the car
# signals left), so the 8 visit policies lie in one strong component of the prepares graph
# and a car searching for a space drives around both rings. Leaving the block (an exit)
# satisfies no goal.

[INPUT]
# hazard: the car must stop
hazard
# park: a free space next to the car (only sensed next to a space)
park

[OUTPUT]
policy : Policies
signalL
signalR
stop

[ENV_INIT]
# phi_1^e (traffic): initially there is no need to stop
!hazard
# phi_1^e (parking): initially there is no parking near the vehicle
!park

[ENV_TRANS]
# phi_t^e (traffic) = [](TRUE): no restriction on hazard
# phi_t^e (parking) line 1: [](!(| ParkPolicy) & !(| PreparesParkPolicy) -> !O park)
!(policy in ParkPolicy) & !(policy in PreparesParkPolicy) -> !park'
# phi_t^e (parking) line 2: [](park & (| ParkPolicy) -> O park): park stays true after parking
park & policy in ParkPolicy -> park'

[ENV_LIVENESS]
# phi_g^e = []<>(TRUE): no assumption that a free space exists

[SYS_INIT]
# phi_1^s: in the domain of an initial policy, no turn signal, not stopped
policy in InitialPolicy & !signalL & !signalR & !stop

[SYS_TRANS]
# phi_t^s line 1: Phi_i -> (O Phi_i | O Phi_j, j in SuccessorsOfPolicy_i) (prepares graph)
policy' = policy | policy' in Successors(policy)
# phi_t^s line 2: left turn <-> signalL
policy' in LeftTurnPolicies <-> signalL'
# phi_t^s line 3: right turn <-> signalR
policy' in RightTurnPolicies <-> signalR'
# phi_t^s line 4: O hazard <-> O stop
hazard' <-> stop'
# phi_t^s (parking) line 1: /\_{i in ParkPolicy} [](!O park -> !O Phi_i): no space, no parking
forall i in ParkPolicy: !park' -> !(policy' = i)
# phi_t^s (parking) line 2: [](O park -> O(| ParkPolicy)): a free space, park there
park' -> policy' in ParkPolicy

[SYS_LIVENESS]
# phi_g^s (parking): /\_{i in VisitPolicy} []<>(Phi_i | park | stop): visit every ring lane,
# here without the article's "| stop" (parking_all_eight_lanes.spec keeps it): with it, every
# stop (each red light) counts as a visit of the lane the strategy is heading for, and a car
# may circle one ring for minutes (seed 9 of the article's scenario: 450 s on the inner
# ring while the only free space was on the outer one). Still realizable: stop constrains
# no policy change (the discrete car may move on while stopped), so no hazard pattern can
# keep it from a visit policy.
forall i in VisitPolicy: policy = i | park
