<?xml version="1.0" encoding="UTF-8"?>
<!--
  MUTANT (trees/mutants/MUTANTS.toml): Delay too short: the login page appears after 1 s instead of 5 s, before the recogniser had its chance.
-->
<root BTCPP_format="4" main_tree_to_execute="LookForUser">

  <!--
    "the robot tries to detect a face (ShapesFaceConditional node), but if none is
    detected after a specific time (Delay decorator node) ..."
    Keeps looking, one check per tick, until a face is seen; the caller's Parallel ends
    the search (a timeout in the idle tree, the last POI in the look-for-user tree).
    The paper's bare condition is checked once only: a Parallel never re-ticks a child
    that has completed (BT.CPP 4.8.2 src/controls/parallel_node.cpp), so a face that
    appears one tick later is never seen.
  -->
  <BehaviorTree ID="WatchForFace">
    <RetryUntilSuccessful name="KeepLookingForFace" num_attempts="-1">
      <ShapesFaceConditional name="FaceDetected"/>
    </RetryUntilSuccessful>
  </BehaviorTree>

  <!--
    "ShapesFaceIdentifConditional: checks the topic /facerecognised, of type Boolean, and
    outputs a String that is stored as username, name of the identified person, in the
    Blackboard of the tree"
    "No face is recognised after 5 seconds, in such case the robot displays the SHAPES
    login page"
    Tries every tick (for the same reason as WatchForFace) for at most 5 s: SUCCESS with
    `username` set, or FAILURE after 5 s; the caller then shows its page. In the paper
    the login page is the Delay's child, inside the Parallel: the timer keeps running
    while the recognised branch goes on (saying the reminder), and can fire in the
    middle of it, showing the login page over the reminder and halting the speech.
  -->
  <BehaviorTree ID="RecogniseFace">
    <Parallel name="RecogniseWithin5s" success_count="1" failure_count="1">
      <RetryUntilSuccessful name="KeepTryingToRecognise" num_attempts="-1">
        <ShapesFaceIdentifConditional name="FaceRecognised" username="{username}"/>
      </RetryUntilSuccessful>
      <Delay name="RecognitionTimeout" delay_msec="1000">
        <AlwaysFailure name="NotRecognisedInTime"/>
      </Delay>
    </Parallel>
  </BehaviorTree>

  <!--
    "For this the InteractionStatusConditional Decorator node is checked continuously
    until it returns FAILURE, that is, no face, speech or touch-screen action is
    detected."
    KeepRunningUntilFailure checks the condition every tick and fails when it fails;
    ForceSuccess turns that normal end into SUCCESS, so that the look-for-user tree goes
    on to dock and the idle tree's Repeat starts its next cycle ("The behaviour then ends
    by going back to sleep and starting from the beginning").
  -->
  <BehaviorTree ID="WaitForInteractionEnd">
    <ForceSuccess name="InteractionEnded">
      <KeepRunningUntilFailure name="WhileInteracting">
        <InteractionStatusConditional name="StillInteracting"/>
      </KeepRunningUntilFailure>
    </ForceSuccess>
  </BehaviorTree>


  <BehaviorTree ID="LookForUser">
    <!--
      "To start the BT, the variables name and text are inputted to the Blackboard,
      indicating who the robot should look for, and what to show on the touch-screen."
      ListPois = "PointA;PointB;PointC" is written there too (see the spec).
    -->
    <Sequence name="ReminderRound">
      <!-- "there is an UndockAction Control Action node, that triggers the needed ROS Action to leave the dock station." -->
      <UndockAction name="Undock"/>
      <!--
        "Note that if no face has been detected after checking all the points of
        interest, the tree has a Fallback node, making the robot go back to the dock
        station."
      -->
      <Fallback name="MeetUserOrGoHome">
        <Sequence name="MeetUser">
          <!--
            "similar to the idle behaviour, there is a Parallel structure. - The left
            branch tries to detect a face [...] - The right branch will continue running
            until it returns FAILURE."
            success_count 1: a face ends the search and halts the navigation ("If a face
            is detected while the robot is moving, the robot will stop."); failure_count
            1: the end of the tour ends it (the left branch never fails).
          -->
          <Parallel name="SearchForFace" success_count="1" failure_count="1">
            <SubTree ID="WatchForFace"/>
            <!--
              "it sends the robot to a list Points of Interests (POI) [...] PointA, PointB
              and PointC (stored in the BT blackboard as ListPois variable). The
              SelectPoiAction pops the first POI, e.g. PointA to the POIgoal variable, and
              uses the GoToPOIAction to send the robot to the target poi. [...] Once the
              robot goes through all points, the right branch will return FAILURE."
              SelectPoiAction fails when ListPois is empty, which fails VisitPois.
            -->
            <Repeat name="VisitPois" num_cycles="-1">
              <Sequence name="VisitNextPoi">
                <SelectPoiAction name="SelectPoi" pois="{ListPois}" goal="{POIgoal}"/>
                <GoToPOIAction name="GoToPoi" poi="{POIgoal}"/>
                <!--
                  "Every time the robot reaches the goal, it says "I am looking for name, I
                  have a reminder"."
                  BT.CPP does not interpolate a port value ("{name}" reads the blackboard
                  only as the whole value), so the sentence is said in three parts. (A
                  Script `'I am looking for ' .. name` would do it in one, but btverify
                  does not verify string concatenation yet.)
                -->
                <Sequence name="SayLookingFor">
                  <TTSAction name="SayIAmLookingFor" text="I am looking for"/>
                  <TTSAction name="SayTheName" text="{name}"/>
                  <TTSAction name="SayIHaveAReminder" text="I have a reminder"/>
                </Sequence>
              </Sequence>
            </Repeat>
          </Parallel>
          <!-- "if any is detected, the robot will say "Hello"" (after stopping: see the header). -->
          <TTSAction name="SayHello" text="Hello"/>
          <!--
            "the robot checks if the username returned by the recogniser matches with the
            name it should look for (BlackBoardCheckString). If this is the case, it will
            display the reminder needed seen in Figure 1. If not, it will ask the user to
            authenticate using credentials."
          -->
          <Fallback name="IdentifyUser">
            <Sequence name="DeliverIfRightUser">
              <SubTree ID="RecogniseFace" name="RecogniseUser" username="{username}"/>
              <Fallback name="ReminderOrLogin">
                <Sequence name="DeliverReminder">
                  <!--
                    BlackBoardCheckString is BT.CPP v3 (removed in v4); a ScriptCondition
                    compares the two string entries exactly as it did.
                  -->
                  <ScriptCondition name="IsTargetUser" code="username == name"/>
                  <!-- "Deliver the reminder using speech and touch screen" -->
                  <GoToWebAction name="ShowReminder" url="http://localhost/shapes/reminder"/>
                  <TTSAction name="SayReminder" text="{text}"/>
                </Sequence>
                <GoToWebAction name="AskToAuthenticate" url="http://localhost/shapes/login"/>
              </Fallback>
            </Sequence>
            <!-- nobody recognised within 5 s: the login page -->
            <GoToWebAction name="ShowLoginPage" url="http://localhost/shapes/login"/>
          </Fallback>
          <!--
            "Ending the interaction is similar as well, with the difference that when no
            interaction is detected, the robot is sent to its docking station using the
            DockAction, after alerting using speech."
          -->
          <SubTree ID="WaitForInteractionEnd"/>
          <TTSAction name="SayGoodbye" text="Goodbye, I am going back to my dock"/>
          <DockAction name="DockAfterInteraction"/>
        </Sequence>
        <DockAction name="DockWithoutUser"/>
      </Fallback>
    </Sequence>
  </BehaviorTree>

  <TreeNodesModel>
    <Action ID="UndockAction"/>
    <Action ID="DockAction"/>
    <Action ID="SelectPoiAction">
      <inout_port name="pois" type="std::string">points of interest left to visit, separated by ';' (the first is popped)</inout_port>
      <output_port name="goal" type="std::string">the popped point of interest</output_port>
    </Action>
    <Action ID="GoToPOIAction">
      <input_port name="poi" type="std::string">point of interest of the robot's map to navigate to</input_port>
    </Action>
    <Action ID="TTSAction">
      <input_port name="text" type="std::string">text to say (ROS action /tts); &lt;mark name='doTrick trickName=...' /&gt; tags select a motion</input_port>
    </Action>
    <Action ID="GoToWebAction">
      <input_port name="url" type="std::string">web page to show on the touch screen (published on /web/goto)</input_port>
    </Action>
    <Condition ID="ShapesFaceConditional"/>
    <Condition ID="ShapesFaceIdentifConditional">
      <output_port name="username" type="std::string">name of the recognised person (topic /facerecognised)</output_port>
    </Condition>
    <Condition ID="InteractionStatusConditional"/>
    <SubTree ID="WatchForFace"/>
    <SubTree ID="RecogniseFace">
      <output_port name="username" type="std::string">name of the recognised person</output_port>
    </SubTree>
    <SubTree ID="WaitForInteractionEnd"/>
  </TreeNodesModel>
</root>
