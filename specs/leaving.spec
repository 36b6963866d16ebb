# Leaving: the article's "Leaving" section (Kress-Gazit et al. 2008): the traffic-law formula
# of traffic.spec plus constant inputs Exit Phi_i, i in ExitPolicies; "leave the block, obeying
# traffic rules, through Exit i", i given as input, so that one automaton serves every exit.
# The comment directly above a line names the article formula it encodes.
#
# Bound by courteous.controllers from the deployed policy set:
#   LeavingPolicies     the policy variable's domain: the leaving composites and the driving
#                       policies (no parking composites, no entry stubs); value v is
#                       LeavingPolicies[v]
#   Successors(p)       prepares-graph successors of p within LeavingPolicies
#   LeavePolicy         the 40 leaving composites: the initial policies of this controller
#                       (the article's InitialPolicy of the leaving formula)
#   ExitPolicies        the 10 exit policies (last cell of each exit stub)
#   LeftTurnPolicies, RightTurnPolicies
#
# Departures from the article's text (see courteous/controllers.py and the report):
# - phi_t^e: the article writes \/_i (Exit_i <-> O Exit_i); "the inputs are constant" is the
#   conjunction /\_i, which is what is encoded (with \/ the environment could switch exits).
# - phi_t^s line 2: the left signal is also on during the leaving composite (the manoeuvre's
#   "left signal on from the start"); with the article's line alone, phi_1^s turns it on and the
#   very next step (still leaving the space) would have to turn it off.

[INPUT]
# hazard: the car must stop
hazard
# Exit Phi_i: the exit to use, constant (exit[i] for each i in ExitPolicies)
exit[ExitPolicies]

[OUTPUT]
policy : LeavingPolicies
signalL
signalR
stop

[ENV_INIT]
# phi_1^e (traffic): initially there is no need to stop
!hazard
# phi_1^e (leaving): \/_{i in ExitPolicies} (Exit_i & /\_{j != i} !Exit_j): exactly one exit
exists i in ExitPolicies: exit[i] & (forall j in ExitPolicies: j = i | !exit[j])

[ENV_TRANS]
# phi_t^e (traffic) = [](TRUE): no restriction on hazard
# phi_t^e (leaving): (Exit_i <-> O Exit_i) for each i in ExitPolicies: the exit is constant
forall i in ExitPolicies: exit[i] <-> exit[i]'

[ENV_LIVENESS]
# phi_g^e = []<>(TRUE)

[SYS_INIT]
# phi_1^s (leaving): in a leaving policy, left signal on, no right signal, not stopped
policy in LeavePolicy & signalL & !signalR & !stop

[SYS_TRANS]
# phi_t^s line 1: Phi_i -> (O Phi_i | O Phi_j, j in SuccessorsOfPolicy_i) (prepares graph)
policy' = policy | policy' in Successors(policy)
# phi_t^s line 2: left turn <-> signalL (and while leaving the space, see the header)
policy' in LeftTurnPolicies | policy' in LeavePolicy <-> signalL'
# phi_t^s line 3: right turn <-> signalR
policy' in RightTurnPolicies <-> signalR'
# phi_t^s line 4: O hazard <-> O stop
hazard' <-> stop'

[SYS_LIVENESS]
# phi_g^s (leaving): /\_{i in ExitPolicies} []<>((Phi_i <-> Exit_i) | stop): reach the exit
forall i in ExitPolicies: (policy = i <-> exit[i]) | stop
